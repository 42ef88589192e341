// SPDX-License-Identifier: MIT
// Assembly of the pressure Poisson equation (method.md §3) against known answers on lattices.
#include "kernels/ppe.hpp"

#include "kernels/lattice.hpp"
#include "kernels/number_density.hpp"
#include "kernels/weight.hpp"
#include "tests/support/particle_block.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace wcmps::kernels::ppe {

namespace {

// l0 = 2^-7 m: lattice coordinates and squared distances are exact, so neighbours at exactly
// r = re (4 l0 is a lattice distance) get weight 0 on every particle alike.
constexpr Real kL0 = 0.0078125;
constexpr Real kCell = 4.25 * kL0;  // >= the Laplacian radius 4.0 l0 (+ a skin)
constexpr Real kRho0 = 1000;        // [kg/m^3]
constexpr Real kDt = 1e-3;          // [s]

template <class W>
Params lattice_params(const W& w_lap, const W& w_src, Laplacian lap, Source src, Real alpha) {
    const LatticeConstants cl = square_lattice_constants(w_lap, kL0);
    const LatticeConstants cs = square_lattice_constants(w_src, kL0);
    Params p;
    p.laplacian = lap;
    p.source = src;
    p.rho0 = kRho0;
    p.dt = kDt;
    p.n0 = cs.n0;
    p.n0_lap = cl.n0;
    p.lambda_lap = cl.lambda;
    p.gamma_r = 0.05;
    p.alpha = alpha;
    return p;
}

std::vector<Real> densities(const test::ParticleBlock& b, const KoshizukaWeight& w) {
    std::vector<Real> nd(b.n());
    number_density(b.size(), b.x(), b.y(), b.cells.view(), w, nd.data());
    return nd;
}
std::vector<Real> densities(const test::ParticleBlock& b, const CubicWeight& w) {
    std::vector<Real> nd(b.n());
    number_density(b.size(), b.x(), b.y(), b.cells.view(), w, nd.data());
    return nd;
}

template <class W>
System assemble_block(const test::ParticleBlock& b, const W& w_lap, const W& w_src,
                      const Params& prm, const std::vector<Real>& nd,
                      const std::vector<std::int32_t>& surface,
                      const std::vector<Real>* u = nullptr, const std::vector<Real>* v = nullptr) {
    System sys;
    assemble(b.size(), b.x(), b.y(), u ? u->data() : nullptr, v ? v->data() : nullptr, nd.data(),
             b.kind(), surface.data(), b.cells.view(), w_lap, w_src, prm, sys);
    return sys;
}

/// max |M_rc - M_cr| over the stored entries (an entry missing on one side counts fully).
Real asymmetry(const Matrix& m) {
    Real worst = 0;
    for (Index r = 0; r < m.outerSize(); ++r)
        for (Matrix::InnerIterator it(m, r); it; ++it)
            worst = std::max(worst, std::abs(it.value() - m.coeff(it.col(), r)));
    return worst;
}

Real row_sum(const Matrix& m, Index r) {
    Real s = 0;
    for (Matrix::InnerIterator it(m, r); it; ++it)
        s += it.value();
    return s;
}

/// Laplacian pair coefficient as the assembly should use it, computed independently.
Real pair_coefficient(const KoshizukaWeight& w, const Params& p, Real r2) {
    if (!(r2 > 0 && r2 < w.re2)) return 0;
    const Real r = std::sqrt(r2);
    return p.laplacian == Laplacian::Standard ? 4 / (p.lambda_lap * p.n0_lap) * (w.re / r - 1)
                                              : 3 * w.re / (r * r * r) / p.n0_lap;
}

/// Distance from particle i to the outer edge of the block (its bounding box) [m].
Real depth_inside(const test::ParticleBlock& b, Index i) {
    Real x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (Index j = 0; j < b.size(); ++j) {
        x0 = std::min(x0, b.x()[j]);
        x1 = std::max(x1, b.x()[j]);
        y0 = std::min(y0, b.y()[j]);
        y1 = std::max(y1, b.y()[j]);
    }
    return std::min({b.x()[i] - x0, x1 - b.x()[i], b.y()[i] - y0, y1 - b.y()[i]});
}

std::vector<std::int32_t> no_surface(const test::ParticleBlock& b) {
    return std::vector<std::int32_t>(b.n(), 0);
}

/// The box of the symmetry tests: 26 x 26 lattice points, 3 dummy rings, 2 wall rings.
test::ParticleBlock closed_box(Real spacing = kL0, Real jitter = 0) {
    return test::ParticleBlock(26, 26, spacing, 3, 2, kCell, false, jitter);
}

}  // namespace

// 1. -A is exactly symmetric (the pair coefficient depends on r_ij^2 only, and x_j - x_i is
// exactly -(x_i - x_j) in floating point), has a positive diagonal, and its rows are the fluid
// and wall-layer particles only.
TEST(PpeAssembly, MatrixIsExactlySymmetricWithPositiveDiagonal) {
    const test::ParticleBlock b = closed_box();
    Index unknowns = 0;
    for (Index i = 0; i < b.size(); ++i)
        unknowns += b.kind()[i] != kDummy ? 1 : 0;
    ASSERT_GT(unknowns, 300);
    Index centre = -1;
    for (Index i = 0; i < b.size(); ++i)
        if (b.x()[i] == 0 && b.y()[i] == 13 * kL0) centre = i;
    ASSERT_GE(centre, 0);
    for (const Laplacian lap : {Laplacian::Standard, Laplacian::HL}) {
        {
            const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
            const Params prm = lattice_params(wl, ws, lap, Source::Pnd, 1e-7);
            const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), no_surface(b));
            ASSERT_EQ(sys.rows(), unknowns);
            EXPECT_EQ(asymmetry(sys.matrix), 0.0);
            const Matrix t = sys.matrix.transpose();
            EXPECT_EQ((sys.matrix - t).norm(), 0.0);
            EXPECT_GT(sys.matrix.diagonal().minCoeff(), 0.0);
            for (Index r = 0; r < sys.rows(); ++r)
                ASSERT_NE(b.kind()[sys.particle_of_row[static_cast<std::size_t>(r)]], kDummy);
            // 4 l0 support: 44 neighbours + the diagonal at the centre of the box.
            const Index r = sys.row_of[static_cast<std::size_t>(centre)];
            ASSERT_GE(r, 0);
            EXPECT_EQ(sys.matrix.innerVector(r).nonZeros(), 45);
        }
        {
            const CubicWeight wl(4.0 * kL0), ws(2.1 * kL0);
            const Params prm = lattice_params(wl, ws, lap, Source::Pnd, 1e-7);
            const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), no_surface(b));
            EXPECT_EQ(asymmetry(sys.matrix), 0.0);
            EXPECT_GT(sys.matrix.diagonal().minCoeff(), 0.0);
        }
    }
}

// 2. Without a free surface every row of A sums to -alpha rho0/dt^2: the diagonal is minus the
// sum of the off-diagonal coefficients, and dummies are in neither (so this holds next to the
// walls too).
TEST(PpeAssembly, RowSumIsTheWeakCompressibilityTerm) {
    const test::ParticleBlock b = closed_box();
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    for (const Laplacian lap : {Laplacian::Standard, Laplacian::HL}) {
        const Params prm = lattice_params(wl, ws, lap, Source::Pnd, 1e-6);
        const Real shift = prm.alpha * kRho0 / (kDt * kDt);  // 1000 [1/m^2]
        const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), no_surface(b));
        Real worst = 0;
        for (Index r = 0; r < sys.rows(); ++r)  // sum_j A_ij = -(sum_j M_ij)
            worst = std::max(worst, std::abs(-row_sum(sys.matrix, r) - (-shift)));
        EXPECT_LE(worst, 1e-12 * shift) << "max |sum_j A_ij + alpha rho0/dt^2| = " << worst;
        // ... and alpha = 0 gives zero row sums (up to the round-off of the diagonal).
        Params p0 = prm;
        p0.alpha = 0;
        const System s0 = assemble_block(b, wl, ws, p0, densities(b, ws), no_surface(b));
        for (Index r = 0; r < s0.rows(); ++r)
            ASSERT_NEAR(row_sum(s0.matrix, r), 0.0, 1e-13 * s0.matrix.coeff(r, r)) << r;
    }
}

// The diagonal sums over all fluid and wall neighbours including free-surface ones, the
// off-diagonals only over unknowns; dummies and surface particles have no row.
TEST(PpeAssembly, SurfaceNeighboursEnterTheDiagonalOnlyAndDummiesNothing) {
    // Tank open at the top: 3 dummy + 2 wall rings at the bottom and sides; the top two rows
    // of fluid are free-surface particles.
    const test::ParticleBlock b(24, 22, kL0, 3, 2, kCell, true);
    std::vector<std::int32_t> surface(b.n(), 0);
    for (Index i = 0; i < b.size(); ++i)
        surface[static_cast<std::size_t>(i)] =
            (b.kind()[i] == kFluid && b.y()[i] >= 20 * kL0) ? 1 : 0;
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    for (const Laplacian lap : {Laplacian::Standard, Laplacian::HL}) {
        const Params prm = lattice_params(wl, ws, lap, Source::Pnd, 1e-7);
        const Real shift = prm.alpha * kRho0 / (kDt * kDt);
        const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), surface);
        Index expected_rows = 0, rows_touching_surface = 0;
        for (Index i = 0; i < b.size(); ++i) {
            const bool unknown = b.kind()[i] != kDummy && surface[static_cast<std::size_t>(i)] == 0;
            const Index r = sys.row_of[static_cast<std::size_t>(i)];
            ASSERT_EQ(r >= 0, unknown) << i;
            if (!unknown) continue;
            ++expected_rows;
            ASSERT_EQ(sys.particle_of_row[static_cast<std::size_t>(r)], i);
            // Brute force over all particles.
            Real diag = 0, off = 0, surf = 0;
            int n_off = 0;
            for (Index j = 0; j < b.size(); ++j) {
                if (j == i || b.kind()[j] == kDummy) continue;
                const Real dx = b.x()[j] - b.x()[i], dy = b.y()[j] - b.y()[i];
                const Real c = pair_coefficient(wl, prm, dx * dx + dy * dy);
                if (c == 0) continue;
                diag += c;
                if (surface[static_cast<std::size_t>(j)]) {
                    surf += c;
                } else {
                    off += c;
                    ++n_off;
                }
            }
            rows_touching_surface += surf > 0 ? 1 : 0;
            EXPECT_NEAR(sys.matrix.coeff(r, r), diag + shift, 1e-12 * (diag + shift)) << i;
            EXPECT_EQ(sys.matrix.innerVector(r).nonZeros(), n_off + 1) << i;
            EXPECT_NEAR(row_sum(sys.matrix, r) - sys.matrix.coeff(r, r), -off, 1e-12 * diag);
            // The row sum exceeds the weak-compressibility term by the surface coefficients.
            EXPECT_NEAR(row_sum(sys.matrix, r), shift + surf, 1e-11 * diag) << i;
        }
        EXPECT_EQ(sys.rows(), expected_rows);
        EXPECT_GT(rows_touching_surface, 40);
        EXPECT_EQ(asymmetry(sys.matrix), 0.0);
    }
}

// 3. The standard MPS Laplacian with the lattice lambda is exact for p = x^2 + y^2 (lap p = 4)
// at every row whose 4 l0 support holds no dummy: sum_j r_ij^2 w_ij = lambda n0 by definition.
TEST(PpeAssembly, StandardLaplacianIsExactForAQuadraticOnTheLattice) {
    const test::ParticleBlock b(30, 30, kL0, 3, 2, kCell);
    auto check = [&](const auto& wl, const auto& ws) {
        const Params prm = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 0.0);
        const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), no_surface(b));
        Vector p(sys.rows());
        for (Index r = 0; r < sys.rows(); ++r) {
            const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
            p(r) = b.x()[i] * b.x()[i] + b.y()[i] * b.y()[i];
        }
        const Vector lap = -(sys.matrix * p);  // A p = <lap p>
        int checked = 0;
        Real worst = 0;
        for (Index r = 0; r < sys.rows(); ++r) {
            const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
            if (b.distance_to_dummy(i) < wl.re) continue;
            worst = std::max(worst, std::abs(lap(r) - 4.0));
            ++checked;
        }
        EXPECT_GT(checked, 100);
        EXPECT_LE(worst, 1e-10) << "max |<lap p> - 4| = " << worst;
    };
    check(KoshizukaWeight(4.0 * kL0), KoshizukaWeight(2.1 * kL0));
    check(CubicWeight(4.0 * kL0), CubicWeight(2.1 * kL0));
}

// HL on the same quadratic: <lap p> = (1/n0) sum_j c(r_j) r_j^2, which is not 4 on a lattice.
// For w = re/r - 1, c r^2 = 3 re / r, so <lap p> = (3/n0) sum_j re/r_j = 3 (n0 + N)/n0 with N
// the lattice neighbours: at re = 4 l0, 3 (35.6092 + 44)/35.6092 = 6.7069 (68 % above 4; the
// continuum limit re/l0 -> inf is 6). For the cubic weight: 9.4324 (continuum limit 8).
TEST(PpeAssembly, HlLaplacianOfAQuadraticOnTheLattice) {
    const test::ParticleBlock b(30, 30, kL0, 3, 2, kCell);
    auto measure = [&](const auto& wl, const auto& ws) {
        const Params prm = lattice_params(wl, ws, Laplacian::HL, Source::Pnd, 0.0);
        const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), no_surface(b));
        Vector p(sys.rows());
        for (Index r = 0; r < sys.rows(); ++r) {
            const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
            p(r) = b.x()[i] * b.x()[i] + b.y()[i] * b.y()[i];
        }
        const Vector lap = -(sys.matrix * p);
        Real lo = 1e300, hi = -1e300;
        for (Index r = 0; r < sys.rows(); ++r) {
            const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
            if (b.distance_to_dummy(i) < wl.re) continue;
            lo = std::min(lo, lap(r));
            hi = std::max(hi, lap(r));
        }
        EXPECT_LE(hi - lo, 1e-10);  // the same value at every interior row
        return 0.5 * (lo + hi);
    };
    const KoshizukaWeight wk(4.0 * kL0);
    const LatticeConstants ck = square_lattice_constants(wk, kL0);
    const Real hl_k = measure(wk, KoshizukaWeight(2.1 * kL0));
    EXPECT_NEAR(hl_k, 3 * (ck.n0 + ck.neighbours) / ck.n0, 1e-10);
    EXPECT_NEAR(hl_k, 6.706904831, 1e-8);
    const Real hl_c = measure(CubicWeight(4.0 * kL0), CubicWeight(2.1 * kL0));
    EXPECT_NEAR(hl_c, 9.432422899, 1e-8);
}

// 4. PND source of a uniformly compressed lattice (spacing l0 (1 - eps)), with n* from the
// number-density kernel; at rows with a full 2.1 l0 support n* is the lattice sum at the
// compressed spacing, b = -(rho0/dt^2)(n(l0 (1 - eps))/n0 - 1).
TEST(PpeSource, PndOfAUniformlyCompressedLattice) {
    const Real eps = 0.01;
    const test::ParticleBlock b = closed_box(kL0 * (1 - eps));
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const Params prm = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 1e-7);
    const std::vector<Real> nd = densities(b, ws);
    const System sys = assemble_block(b, wl, ws, prm, nd, no_surface(b));
    const Real n_compressed = square_lattice_constants(ws, kL0 * (1 - eps)).n0;
    const Real b_lattice = -(kRho0 / (kDt * kDt)) * (n_compressed / prm.n0 - 1);
    ASSERT_LT(b_lattice, -1e7);  // 2.6 % denser: -2.6e7 Pa/m^2
    int interior = 0;
    for (Index r = 0; r < sys.rows(); ++r) {
        const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
        const Real expected =
            -(kRho0 / (kDt * kDt)) * (nd[static_cast<std::size_t>(i)] / prm.n0 - 1);
        ASSERT_NEAR(-sys.rhs(r), expected, 1e-12 * std::abs(b_lattice));
        if (depth_inside(b, i) >= ws.re) {
            EXPECT_NEAR(-sys.rhs(r), b_lattice, 1e-10 * std::abs(b_lattice));
            ++interior;
        }
    }
    EXPECT_GT(interior, 300);
}

// A rigid translation is divergence free: the velocity parts of Mixed and HS vanish exactly.
TEST(PpeSource, RigidTranslationHasNoVelocitySource) {
    const test::ParticleBlock b = closed_box(kL0 * 0.99, 0.1);  // disordered and compressed
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const std::vector<Real> nd = densities(b, ws);
    const std::vector<Real> u(b.n(), 0.7), v(b.n(), -0.3);
    const Params mixed = lattice_params(wl, ws, Laplacian::Standard, Source::Mixed, 1e-7);
    const Params hs = lattice_params(wl, ws, Laplacian::Standard, Source::HS, 1e-7);
    const Params pnd = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 1e-7);
    const System sm = assemble_block(b, wl, ws, mixed, nd, no_surface(b), &u, &v);
    const System sh = assemble_block(b, wl, ws, hs, nd, no_surface(b), &u, &v);
    const System sp = assemble_block(b, wl, ws, pnd, nd, no_surface(b));
    Real max_alpha = 0;
    for (Index r = 0; r < sm.rows(); ++r) {
        const Index i = sm.particle_of_row[static_cast<std::size_t>(r)];
        max_alpha = std::max(max_alpha, std::abs(nd[static_cast<std::size_t>(i)] / pnd.n0 - 1));
        // Mixed = gamma_r x PND: u_j - u_i = 0 exactly, so only the rounding of the products.
        EXPECT_NEAR(sm.rhs(r), mixed.gamma_r * sp.rhs(r), 1e-14 * std::abs(sp.rhs(r))) << r;
        EXPECT_EQ(sh.rhs(r), 0.0) << r;
    }
    EXPECT_GT(max_alpha, 1e-3);  // the PND part is not trivially zero
}

// Uniform dilation u = c r: the MPS divergence at a full support is (d/n0) c n_i, i.e. 2c on the
// lattice, so the velocity part of the Mixed source is (rho0/dt) 2c.
TEST(PpeSource, MixedDivergenceOfAUniformDilation) {
    const test::ParticleBlock b = closed_box();
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const Real c = 0.8;  // [1/s]
    std::vector<Real> u(b.n()), v(b.n());
    for (Index i = 0; i < b.size(); ++i) {
        u[static_cast<std::size_t>(i)] = c * b.x()[i];
        v[static_cast<std::size_t>(i)] = c * b.y()[i];
    }
    const std::vector<Real> nd = densities(b, ws);
    const Params prm = lattice_params(wl, ws, Laplacian::Standard, Source::Mixed, 1e-7);
    const System sys = assemble_block(b, wl, ws, prm, nd, no_surface(b), &u, &v);
    const Real expected = kRho0 / kDt * 2 * c;  // 1.6e6 Pa/m^2
    int interior = 0;
    for (Index r = 0; r < sys.rows(); ++r) {
        const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
        if (depth_inside(b, i) < ws.re) continue;
        const Real alpha = (nd[static_cast<std::size_t>(i)] - prm.n0) / prm.n0;
        const Real velocity_part = -sys.rhs(r) + prm.gamma_r * kRho0 / (kDt * kDt) * alpha;
        EXPECT_NEAR(velocity_part, expected, 1e-10 * expected) << r;
        ++interior;
    }
    EXPECT_GT(interior, 300);
}

// HS source of a uniform dilation: Dn/Dt = c sum_j w'(r_j) r_j = c dn/ds, the rate of the
// lattice density under an isotropic stretch s. For w = re/r - 1, sum_j w' r = -(n0 + N):
// b = (rho0/(n0 dt)) c (n0 + N). For the cubic weight, compared with a finite difference.
TEST(PpeSource, HsOfAUniformDilationIsTheLatticeDensityRate) {
    const test::ParticleBlock b = closed_box();
    const Real c = -0.6;  // compressing [1/s]
    std::vector<Real> u(b.n()), v(b.n());
    for (Index i = 0; i < b.size(); ++i) {
        u[static_cast<std::size_t>(i)] = c * b.x()[i];
        v[static_cast<std::size_t>(i)] = c * b.y()[i];
    }
    auto interior_rhs = [&](const auto& wl, const auto& ws, Real expected) {
        const Params prm = lattice_params(wl, ws, Laplacian::Standard, Source::HS, 1e-7);
        const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), no_surface(b), &u, &v);
        int interior = 0;
        for (Index r = 0; r < sys.rows(); ++r) {
            const Index i = sys.particle_of_row[static_cast<std::size_t>(r)];
            if (depth_inside(b, i) < ws.re) continue;
            ASSERT_NEAR(-sys.rhs(r), expected, 1e-9 * std::abs(expected)) << r;
            ++interior;
        }
        EXPECT_GT(interior, 300);
    };
    {
        const KoshizukaWeight ws(2.1 * kL0);
        const LatticeConstants cs = square_lattice_constants(ws, kL0);
        ASSERT_EQ(cs.neighbours, 12);
        const Real expected = kRho0 / (cs.n0 * kDt) * c * (cs.n0 + cs.neighbours);
        EXPECT_LT(expected, 0);  // compression: b < 0, pressure up
        interior_rhs(KoshizukaWeight(4.0 * kL0), ws, expected);
    }
    {
        const CubicWeight ws(2.1 * kL0);
        const Real n0 = square_lattice_constants(ws, kL0).n0;
        const Real h = 1e-5;
        const Real dn_ds = (square_lattice_constants(ws, kL0 * (1 + h)).n0 -
                            square_lattice_constants(ws, kL0 * (1 - h)).n0) /
                           (2 * h);
        const Real expected = -kRho0 / (n0 * kDt) * c * dn_ds;
        // Finite difference: O(h^2) and round-off 1e-16 n0 / h, both far below 1e-9 relative.
        interior_rhs(CubicWeight(4.0 * kL0), ws, expected);
    }
}

// HS_ECS = HS - (rho0/dt^2)(|alpha| beta + |beta| alpha) at every row (alpha = (n* - n0)/n0,
// beta = (dt/n0) Dn/Dt, recovered from the HS row); for a compressed (alpha > 0) and
// compressing (beta > 0) state it strengthens the HS source.
TEST(PpeSource, EcsAddsTheCompensatingTerms) {
    const test::ParticleBlock b = closed_box(kL0 * 0.99);
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const Real c = -0.6;
    std::vector<Real> u(b.n()), v(b.n());
    for (Index i = 0; i < b.size(); ++i) {
        u[static_cast<std::size_t>(i)] = c * b.x()[i];
        v[static_cast<std::size_t>(i)] = c * b.y()[i];
    }
    const std::vector<Real> nd = densities(b, ws);
    const Params hs = lattice_params(wl, ws, Laplacian::Standard, Source::HS, 1e-7);
    const Params ecs = lattice_params(wl, ws, Laplacian::Standard, Source::HS_ECS, 1e-7);
    const System sh = assemble_block(b, wl, ws, hs, nd, no_surface(b), &u, &v);
    const System se = assemble_block(b, wl, ws, ecs, nd, no_surface(b), &u, &v);
    const Real k = kRho0 / (kDt * kDt);
    int strengthened = 0;
    for (Index r = 0; r < sh.rows(); ++r) {
        const Index i = sh.particle_of_row[static_cast<std::size_t>(r)];
        const Real alpha = (nd[static_cast<std::size_t>(i)] - hs.n0) / hs.n0;
        const Real b_hs = -sh.rhs(r);
        const Real beta = -b_hs / k;
        const Real expected = b_hs - k * (std::abs(alpha) * beta + std::abs(beta) * alpha);
        ASSERT_NEAR(-se.rhs(r), expected, 1e-12 * (std::abs(b_hs) + k * std::abs(alpha)));
        if (depth_inside(b, i) >= ws.re) {
            ASSERT_GT(alpha, 0);
            ASSERT_GT(beta, 0);
            EXPECT_LT(-se.rhs(r), b_hs);
            ++strengthened;
        }
    }
    EXPECT_GT(strengthened, 300);
}

// 6. Gather form and concatenation in row order: the same matrix and right-hand side bit for
// bit for 1, 2 and 3 threads (3 splits the rows unevenly).
TEST(PpeAssembly, BitwiseIdenticalForOneTwoAndThreeThreads) {
    const test::ParticleBlock b(40, 34, kL0, 3, 2, kCell, true, 0.25);  // jittered open tank
    std::vector<std::int32_t> surface(b.n(), 0);
    for (Index i = 0; i < b.size(); ++i)
        surface[static_cast<std::size_t>(i)] =
            (b.kind()[i] == kFluid && b.y()[i] > 31.5 * kL0) ? 1 : 0;
    std::vector<Real> u(b.n()), v(b.n());
    for (Index i = 0; i < b.size(); ++i) {
        u[static_cast<std::size_t>(i)] = std::sin(40 * b.y()[i]);
        v[static_cast<std::size_t>(i)] = std::cos(30 * b.x()[i]) * b.y()[i];
    }
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const std::vector<Real> nd = densities(b, ws);
    const int nt0 = omp_get_max_threads();
    for (const Laplacian lap : {Laplacian::Standard, Laplacian::HL})
        for (const Source src : {Source::Pnd, Source::Mixed, Source::HS_ECS}) {
            const Params prm = lattice_params(wl, ws, lap, src, 1e-7);
            std::vector<System> out;
            for (const int nt : {1, 2, 3}) {
                omp_set_num_threads(nt);
                out.push_back(assemble_block(b, wl, ws, prm, nd, surface, &u, &v));
            }
            omp_set_num_threads(nt0);
            const Matrix& m1 = out[0].matrix;
            ASSERT_GT(m1.nonZeros(), 20000);
            for (std::size_t k = 1; k < out.size(); ++k) {
                const Matrix& mk = out[k].matrix;
                ASSERT_EQ(mk.nonZeros(), m1.nonZeros());
                ASSERT_EQ(mk.rows(), m1.rows());
                for (Index r = 0; r <= m1.rows(); ++r)
                    ASSERT_EQ(mk.outerIndexPtr()[r], m1.outerIndexPtr()[r]);
                for (Index e = 0; e < m1.nonZeros(); ++e) {
                    ASSERT_EQ(mk.innerIndexPtr()[e], m1.innerIndexPtr()[e]);
                    ASSERT_EQ(mk.valuePtr()[e], m1.valuePtr()[e]);
                }
                for (Index r = 0; r < m1.rows(); ++r)
                    ASSERT_EQ(out[k].rhs(r), out[0].rhs(r));
            }
        }
}

// Reusing a System (buffers kept) gives the same result as a fresh one; columns ascend.
TEST(PpeAssembly, ReusedSystemIsRebuiltAndColumnsAscend) {
    const test::ParticleBlock big(30, 30, kL0, 3, 2, kCell, false, 0.2);
    const test::ParticleBlock small = closed_box();
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const Params prm = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 1e-7);
    const std::vector<Real> nd_big = densities(big, ws), nd_small = densities(small, ws);
    const std::vector<std::int32_t> s_big = no_surface(big), s_small = no_surface(small);
    System reused;
    assemble(big.size(), big.x(), big.y(), nullptr, nullptr, nd_big.data(), big.kind(),
             s_big.data(), big.cells.view(), wl, ws, prm, reused);
    assemble(small.size(), small.x(), small.y(), nullptr, nullptr, nd_small.data(), small.kind(),
             s_small.data(), small.cells.view(), wl, ws, prm, reused);
    const System fresh = assemble_block(small, wl, ws, prm, nd_small, s_small);
    ASSERT_EQ(reused.rows(), fresh.rows());
    ASSERT_EQ(reused.matrix.nonZeros(), fresh.matrix.nonZeros());
    EXPECT_EQ((reused.matrix - fresh.matrix).norm(), 0.0);
    EXPECT_EQ((reused.rhs - fresh.rhs).norm(), 0.0);
    for (Index r = 0; r < fresh.rows(); ++r) {
        const Index* col = fresh.matrix.innerIndexPtr();
        for (Index e = fresh.matrix.outerIndexPtr()[r] + 1; e < fresh.matrix.outerIndexPtr()[r + 1];
             ++e)
            ASSERT_LT(col[e - 1], col[e]);
    }
}

TEST(PpeAssembly, GatherAndScatterFollowTheRowMap) {
    const test::ParticleBlock b(20, 16, kL0, 3, 2, kCell, true);
    std::vector<std::int32_t> surface(b.n(), 0);
    for (Index i = 0; i < b.size(); ++i)
        surface[static_cast<std::size_t>(i)] =
            (b.kind()[i] == kFluid && b.y()[i] >= 14 * kL0) ? 1 : 0;
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const Params prm = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 1e-7);
    const System sys = assemble_block(b, wl, ws, prm, densities(b, ws), surface);
    Vector sol(sys.rows());
    for (Index r = 0; r < sys.rows(); ++r)
        sol(r) = (r % 3 == 0) ? -1.0 - r : 10.0 + r;
    std::vector<Real> p(b.n(), 123.0);
    scatter_solution(sys, sol, b.size(), b.kind(), true, p.data());
    for (Index i = 0; i < b.size(); ++i) {
        const Index r = sys.row_of[static_cast<std::size_t>(i)];
        const Real pi = p[static_cast<std::size_t>(i)];
        if (b.kind()[i] == kDummy)
            EXPECT_EQ(pi, 123.0);  // left to dummy_pressure_from_parent
        else if (r < 0)
            EXPECT_EQ(pi, 0.0);  // free surface
        else
            EXPECT_EQ(pi, std::max(0.0, sol(r)));  // clipped (method.md §3.1 item 5)
    }
    Vector guess;
    std::vector<Real> q(b.n());
    for (Index i = 0; i < b.size(); ++i)
        q[static_cast<std::size_t>(i)] = 0.5 * i;
    gather_guess(sys, q.data(), guess);
    ASSERT_EQ(guess.size(), sys.rows());
    for (Index r = 0; r < sys.rows(); ++r)
        EXPECT_EQ(guess(r), 0.5 * sys.particle_of_row[static_cast<std::size_t>(r)]);
}

TEST(PpeAssembly, RejectsInconsistentParameters) {
    const test::ParticleBlock b(12, 12, kL0, 3, 2, kCell);
    const KoshizukaWeight wl(4.0 * kL0), ws(2.1 * kL0);
    const std::vector<Real> nd = densities(b, ws);
    const std::vector<std::int32_t> s = no_surface(b);
    Params p = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 1e-7);
    p.dt = 0;
    EXPECT_THROW(assemble_block(b, wl, ws, p, nd, s), std::invalid_argument);
    p = lattice_params(wl, ws, Laplacian::Standard, Source::HS, 1e-7);
    EXPECT_THROW(assemble_block(b, wl, ws, p, nd, s), std::invalid_argument);  // no velocities
    p = lattice_params(wl, ws, Laplacian::Standard, Source::Pnd, 1e-7);
    p.lambda_lap = 0;
    EXPECT_THROW(assemble_block(b, wl, ws, p, nd, s), std::invalid_argument);
}

}  // namespace wcmps::kernels::ppe
