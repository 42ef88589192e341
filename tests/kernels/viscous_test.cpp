// SPDX-License-Identifier: MIT
#include "kernels/viscous.hpp"

#include "kernels/kinds.hpp"
#include "kernels/lattice.hpp"
#include "kernels/number_density.hpp"
#include "kernels/weight.hpp"
#include "tests/support/lattice.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace wcmps::kernels {

namespace {
struct Field2D {
    Real l0 = 0.01;
    test::Lattice lat{32, 28, 0.01, 4.2 * 0.01};
    CubicWeight w{4 * 0.01};
    LatticeConstants c = square_lattice_constants(w, l0);
    Real grad_coef() const { return kDim / c.n0; }
    Real lap_coef() const { return 2 * kDim / (c.lambda * c.n0); }
    std::size_t n() const { return static_cast<std::size_t>(lat.size()); }
};
}  // namespace

// The MPS gradient is exact for a linear field on a lattice interior: symmetry gives
// sum w x^2/r^2 = sum w y^2/r^2 = n0/2 and cancels the cross terms (style.md §8.6).
TEST(ScalarGradient, LinearFieldIsExactOnLatticeInterior) {
    Field2D s;
    const auto phi = s.lat.sample([](Real x, Real y) { return 3.0 * x - 7.5 * y + 2.0; });
    std::vector<Real> gx(s.n()), gy(s.n());
    scalar_gradient(s.lat.size(), s.lat.x(), s.lat.y(), phi.data(), nullptr, s.lat.cells.view(),
                    s.w, s.grad_coef(), gx.data(), gy.data());
    for (const Index i : s.lat.interior(4 * s.l0)) {
        EXPECT_NEAR(gx[static_cast<std::size_t>(i)], 3.0, 1e-10);
        EXPECT_NEAR(gy[static_cast<std::size_t>(i)], -7.5, 1e-10);
    }
}

// lambda = sum w r^2 / n0 makes the Laplacian of a quadratic field exactly 2d.
TEST(ScalarLaplacian, QuadraticFieldIsExactOnLatticeInterior) {
    Field2D s;
    const auto phi = s.lat.sample([](Real x, Real y) { return x * x + y * y + 0.3 * x; });
    std::vector<Real> lap(s.n());
    scalar_laplacian(s.lat.size(), s.lat.x(), s.lat.y(), phi.data(), nullptr, s.lat.cells.view(),
                     s.w, s.lap_coef(), lap.data());
    for (const Index i : s.lat.interior(4 * s.l0))
        EXPECT_NEAR(lap[static_cast<std::size_t>(i)], 4.0, 1e-8);
}

TEST(ScalarLaplacian, AnisotropicQuadraticGivesTrace) {
    Field2D s;
    const auto phi = s.lat.sample([](Real x, Real y) { return 5 * x * x - 2 * y * y + x * y; });
    std::vector<Real> lap(s.n());
    scalar_laplacian(s.lat.size(), s.lat.x(), s.lat.y(), phi.data(), nullptr, s.lat.cells.view(),
                     s.w, s.lap_coef(), lap.data());
    // sum (phi_j - phi_i) w = 5 sum dx^2 w - 2 sum dy^2 w (odd and mixed terms cancel), and
    // sum dx^2 w = sum dy^2 w = lambda n0 / 2: the trace 2 (5 - 2) = 6 is exact too.
    for (const Index i : s.lat.interior(4 * s.l0))
        EXPECT_NEAR(lap[static_cast<std::size_t>(i)], 6.0, 1e-8);
}

TEST(Divergence, LinearVelocityFieldIsExact) {
    Field2D s;
    const auto u = s.lat.sample([](Real x, Real y) { return 2 * x + 0.5 * y; });
    const auto v = s.lat.sample([](Real x, Real y) { return -x + 4 * y; });
    std::vector<Real> div(s.n());
    divergence(s.lat.size(), s.lat.x(), s.lat.y(), u.data(), v.data(), nullptr, s.lat.cells.view(),
               s.w, s.grad_coef(), div.data());
    for (const Index i : s.lat.interior(4 * s.l0))
        EXPECT_NEAR(div[static_cast<std::size_t>(i)], 6.0, 1e-10);
}

namespace {
/// The worst errors of velocity_derivatives on u = x^2 + 2 y, v = 3 x - y^2 (grad u = (2x, 2),
/// grad v = (3, -2y), lap u = 2, lap v = -2) and the scalar nu = 3 x + y (grad = (3, 1)) over
/// a lattice interior: {Laplacians, velocity gradients, grad nu}.
std::array<Real, 3> known_field_errors(Precision pr) {
    Field2D s;
    auto u = s.lat.sample([](Real x, Real y) { return x * x + 2 * y; });
    auto v = s.lat.sample([](Real x, Real y) { return 3 * x - y * y; });
    const auto nu = s.lat.sample([](Real x, Real y) { return 3 * x + y; });
    std::vector<Real> lu(s.n()), lv(s.n()), a(s.n()), b(s.n()), d(s.n()), gx(s.n()), gy(s.n());
    VelocityDerivatives out{lu.data(), lv.data(), a.data(), b.data(), d.data()};
    std::vector<Real> kind_real(s.n());
    kinds_as_real(s.lat.size(), s.lat.store.data(IntField::Kind), kind_real.data());
    out.nut = nu.data();
    out.kind_real = kind_real.data();
    out.gx_nut = gx.data();
    out.gy_nut = gy.data();
    out.precision = pr;
    velocity_derivatives(s.lat.size(), s.lat.x(), s.lat.y(), u.data(), v.data(),
                         s.lat.store.data(IntField::Kind), s.lat.cells.view(), s.w, s.lap_coef(),
                         s.grad_coef(), out);
    std::array<Real, 3> e{};
    for (const Index i : s.lat.interior(4 * s.l0)) {
        const auto k = static_cast<std::size_t>(i);
        e[0] = std::max({e[0], std::abs(lu[k] - 2.0), std::abs(lv[k] + 2.0)});
        // odd terms cancel: exact for quadratics
        e[1] = std::max({e[1], std::abs(a[k] - 2 * s.lat.x()[i]), std::abs(b[k] - 5.0),
                         std::abs(d[k] + 2 * s.lat.y()[i])});  // b: du/dy + dv/dx
        e[2] = std::max({e[2], std::abs(gx[k] - 3.0), std::abs(gy[k] - 1.0)});
    }
    return e;
}
}  // namespace

TEST(VelocityDerivatives, GradientAndLaplacianOfAKnownField) {
    const auto e = known_field_errors(Precision::Double);
    EXPECT_LT(e[0], 1e-8);
    EXPECT_LT(e[1], 1e-10);
    EXPECT_LT(e[2], 1e-10);
}

// The same in single precision (solver.precision = "single"), to the float round-off: u and v
// (|u| <= 0.7 here) round by 2^-24 of themselves, and the Laplacian's coefficient
// 2d/(lambda n0) ~ 1/l0^2 amplifies that to about 1e-3 (the gradients' d/n0 / l0 ~ 1/l0 to
// about 1e-5). Measured worst errors: Laplacians 7.0e-4, velocity gradients 3.4e-6, grad nu
// 2.9e-6 (double: 1e-8 and 1e-10). The bounds sit 4x above, so that losing a factor of the
// inputs' precision fails. In a run nu lap u carries nu = 1e-6 m^2/s (nu_t ~ 1e-5): the
// Laplacian's round-off is 1e-8 m/s^2 there.
TEST(VelocityDerivatives, SinglePrecisionKnownFieldToItsRoundOff) {
    const auto e = known_field_errors(Precision::Single);
    EXPECT_LT(e[0], 3e-3);
    EXPECT_LT(e[1], 1.5e-5);
    EXPECT_LT(e[2], 1.2e-5);
    EXPECT_GT(e[0] + e[1] + e[2], 0) << "no round-off: not the float pass";
}

TEST(VelocityDerivatives, DiffusionOverWallNeighboursConservesTheContinuityPnd) {
    // remedies.pnd_walls: the wall layer carries a continuity PND and diffuses with the fluid
    // (wall_pnd_rate_and_diffusion). With diffusion_walls the fluid's sum takes the same pair
    // terms with the opposite sign, so over all fluid and wall particles the diffusion sums
    // to zero for any nc: the exchange moves number density, it does not make or destroy it.
    // Without it (fluid neighbours only) the wall-fluid pairs count once, and it does not.
    const Real l0 = 0.01;
    test::Lattice lat(16, 16, l0, 4.2 * l0, 0.2, 5);
    lat.set_bottom_layers(2 * l0, 4 * l0);
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> r(-0.2, 0.2);
    std::vector<Real> nc(sz), u(sz, 0), v(sz, 0);
    for (auto& e : nc)
        e = 5 + r(rng);
    const CubicWeight w(4 * l0);
    const Real hc = 0.03;
    std::vector<Real> lu(sz), lv(sz), a(sz), b(sz), d(sz), fd(sz), rate(sz), wd(sz, 0);
    std::vector<Real> kind_real(sz);
    kinds_as_real(n, kind, kind_real.data());
    wall_pnd_rate_and_diffusion(n, lat.x(), lat.y(), u.data(), v.data(), kind_real.data(),
                                nc.data(), lat.cells.view(), w, hc, nullptr, nullptr, rate.data(),
                                wd.data());
    for (const Precision pr : {Precision::Double, Precision::Single})
        for (const bool walls : {true, false}) {
            VelocityDerivatives out{lu.data(), lv.data(), a.data(), b.data(), d.data()};
            out.precision = pr;
            out.nc = nc.data();
            out.diffusion = fd.data();
            out.hydro_coef = hc;
            out.diffusion_walls = walls;
            out.kind_real = kind_real.data();
            velocity_derivatives(n, lat.x(), lat.y(), u.data(), v.data(), kind, lat.cells.view(), w,
                                 1.0, 1.0, out);
            Real total = 0, scale = 0;
            for (Index i = 0; i < n; ++i) {
                const auto k = static_cast<std::size_t>(i);
                const Real e = kind[i] == kFluid ? fd[k] : (kind[i] == kWall ? wd[k] : 0);
                total += e;
                scale += std::abs(e);
            }
            ASSERT_GT(scale, 1.0);
            // In single precision the fluid's sum is float and the walls' double: each pair term
            // rounds by 2^-24 of itself, so the total is within 2^-23 of the scale (measured
            // 2.0e-9 of it; double 5e-18).
            const Real tol = pr == Precision::Double ? 1e-12 : 1.2e-7;
            if (walls)
                EXPECT_NEAR(total, 0, tol * scale);
            else
                EXPECT_GT(std::abs(total), 1e-3 * scale);
        }
}

TEST(VelocityDerivatives, DiffusionTakesTheCheckerboardByTheLatticeWorstMode) {
    // The loader's stability rule for the explicit PND diffusion (engine/case/build.cpp) rests on
    // the lattice's worst mode S_max (kernels::diffusion_worst_mode): on an interior particle the
    // diffusion sum of the checkerboard nc = n0 + e (-1)^(a+b) is -n0 S(pi, pi) e (-1)^(a+b),
    // and S(pi, pi) is S_max. Checked on the kernel's own sum, hydrostatic term off.
    const Field2D f;
    const Index n = f.lat.size();
    const std::size_t sz = f.n();
    const Real* x = f.lat.x();
    const Real* y = f.lat.y();
    const Real e = 0.01;
    std::vector<Real> nc(sz), u(sz, 0), v(sz, 0), kind_real(sz, Real(kFluid));
    for (std::size_t k = 0; k < sz; ++k) {
        const long a = std::lround(x[k] / f.l0), b = std::lround(y[k] / f.l0);
        nc[k] = f.c.n0 + ((a + b) % 2 == 0 ? e : -e);
    }
    std::vector<Real> lu(sz), lv(sz), gxx(sz), gsh(sz), gyy(sz), ds(sz);
    VelocityDerivatives out{lu.data(), lv.data(), gxx.data(), gsh.data(), gyy.data()};
    out.nc = nc.data();
    out.diffusion = ds.data();
    out.kind_real = kind_real.data();
    velocity_derivatives(n, x, y, u.data(), v.data(), f.lat.store.data(IntField::Kind),
                         f.lat.cells.view(), f.w, 1.0, 1.0, out);
    const Real worst = diffusion_worst_mode(f.w, f.l0);
    int interior = 0;
    for (std::size_t k = 0; k < sz; ++k) {
        const Real m = 4 * f.l0 + 1e-9;  // the full support lies inside the block
        if (x[k] < m || y[k] < m || x[k] > (f.lat.nx - 1) * f.l0 - m ||
            y[k] > (f.lat.ny - 1) * f.l0 - m)
            continue;
        ++interior;
        EXPECT_NEAR(ds[k] / (nc[k] - f.c.n0), -f.c.n0 * worst, 1e-10);
    }
    EXPECT_GT(interior, 100);
}

TEST(VelocityDerivatives, GradientCorrectedDiffusionVanishesForLinearFieldsAndConserves) {
    // remedies.pnd_diffusion_correction = "gradient": the pair term nc_j - nc_i -
    // (L_i + L_j).(r_j - r_i)/2 with the renormalised gradient L (Antuono et al. 2010). For a
    // linear nc, in any direction, every pair term is 0 (L is exact), in the fluid's sum and in
    // the walls'; the hydrostatic form leaves the horizontal part (it only knows the vertical
    // hydrostatic slope). For any nc the pair terms stay antisymmetric: the exchange between
    // fluid and walls sums to zero.
    const Real l0 = 0.01;
    test::Lattice lat(16, 16, l0, 4.2 * l0, 0.2, 5);
    lat.set_bottom_layers(2 * l0, 4 * l0);
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    const CubicWeight w(4 * l0);
    const Real n0 = square_lattice_constants(w, l0).n0, hc = 0.03;
    std::vector<Real> kind_real(sz), u(sz, 0), v(sz, 0), nc(sz), lx(sz), ly(sz);
    kinds_as_real(n, kind, kind_real.data());
    std::vector<Real> lu(sz), lv(sz), a(sz), b(sz), d(sz), fd(sz), rate(sz), wd(sz);
    const auto sums = [&](bool corrected) {
        renormalised_gradient(n, lat.x(), lat.y(), kind_real.data(), nc.data(), lat.cells.view(), w,
                              Real(kWall), n0, lx.data(), ly.data());
        wall_pnd_rate_and_diffusion(n, lat.x(), lat.y(), u.data(), v.data(), kind_real.data(),
                                    nc.data(), lat.cells.view(), w, hc,
                                    corrected ? lx.data() : nullptr,
                                    corrected ? ly.data() : nullptr, rate.data(), wd.data());
        VelocityDerivatives out{lu.data(), lv.data(), a.data(), b.data(), d.data()};
        out.nc = nc.data();
        out.diffusion = fd.data();
        out.hydro_coef = hc;
        out.diffusion_walls = true;
        out.kind_real = kind_real.data();
        if (corrected) {
            out.diffusion_gx = lx.data();
            out.diffusion_gy = ly.data();
        }
        velocity_derivatives(n, lat.x(), lat.y(), u.data(), v.data(), kind, lat.cells.view(), w,
                             1.0, 1.0, out);
        Real total = 0, scale = 0, largest = 0;
        for (Index i = 0; i < n; ++i) {
            const auto k = static_cast<std::size_t>(i);
            const Real e = kind[i] == kFluid ? fd[k] : (kind[i] == kWall ? wd[k] : 0);
            total += e;
            scale += std::abs(e);
            largest = std::max(largest, std::abs(e));
        }
        return std::array<Real, 3>{total, scale, largest};
    };
    for (Index i = 0; i < n; ++i)
        nc[static_cast<std::size_t>(i)] = 5 + 2 * lat.x()[i] - hc * lat.y()[i];
    const auto lin = sums(true);
    EXPECT_LT(lin[2], 1e-12) << "corrected diffusion of a linear field";
    EXPECT_GT(sums(false)[2], 1e-4) << "hydrostatic form on a horizontal slope";
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> r(-0.2, 0.2);
    for (auto& e : nc)
        e = 5 + r(rng);
    const auto rnd = sums(true);
    ASSERT_GT(rnd[1], 1.0);
    EXPECT_NEAR(rnd[0], 0, 1e-12 * rnd[1]);
}

TEST(Sps, EddyViscosityOfSimpleShear) {
    // u = G y: S_xy = G/2, |S| = sqrt(2 * 2 * (G/2)^2) = G, nu_t = (Cs l0)^2 G.
    const Index n = 1;
    const std::int32_t kind[1] = {kFluid};
    const Real G = 4.0, dudx = 0, shear = G, dvdy = 0;
    Real nut = -1;
    sps_eddy_viscosity(n, kind, &dudx, &shear, &dvdy, 0.15, 0.01, &nut);
    EXPECT_NEAR(nut, 0.15 * 0.01 * 0.15 * 0.01 * G, 1e-15);
    Real ax = 0, ay = 0;
    const Real gx = 0, gy = 2.0;  // grad nu_t
    sps_acceleration(n, kind, &dudx, &shear, &dvdy, &gx, &gy, &ax, &ay);
    EXPECT_NEAR(ax, 2 * (G / 2) * gy, 1e-14);  // 2 S_xy d nu_t / dy
    EXPECT_NEAR(ay, 0.0, 1e-14);
}

// A film one particle thick slides at U over a no-slip wall (wall layer + 3 dummy layers at
// rest). The viscous and SPS terms together, (nu + nu_t) lap u + 2 S.grad(nu_t), can only slow
// it down: they pass momentum to the wall, they cannot make energy. The film's nu_t is large,
// (Cs l0)^2 |S| with |S| ~ U / h. With the walls' nu_t = 0 in its gradient, grad nu_t points
// away from the wall, and 2 S_xy d nu_t/dy (S_xy > 0 too) pushes the film forward. Measured
// here (U = 1 m/s, l0 = 0.01 m), push against drag: 0.17 / 0.51 m/s^2 at h = l0 above the wall
// layer, 2.1 / 1.9 at 0.5 l0, 4.2 / 2.6 at 0.4 l0, 9.8 / 3.8 at 0.3 l0. The push grows as
// u nu_t ~ u^2 and as 1/h^2. That is how an IISPH run of LaRocque (l0 = 0.02 m) blew up: a
// particle on the bed at 0.47-0.73 l0 above the wall layer went from 3.6 to 39 m/s with
// nu_t = 0.047 m^2/s. With fluid neighbours only (the kernel's mask; the form with the walls
// was removed, docs/notebook/2026-12-18-removed-options.md) the SPS term of a film vanishes and
// the drag remains, at every height.
TEST(Sps, AFilmSlidingOverAWallIsSlowedDownNotPushed) {
    const Real l0 = 0.01, U = 1.0, nu = 1e-6, cs = 0.15;
    test::Lattice lat(24, 5, l0, 4.2 * l0);
    lat.set_bottom_layers(2.5 * l0, 3.5 * l0);  // rows 0-2 dummy, row 3 wall, row 4 fluid
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    std::vector<Real> u(sz), v(sz, 0), kind_real(sz);
    kinds_as_real(n, kind, kind_real.data());
    Real* y = lat.store.data(RealField::Y);
    const Real h = 0.4;  // film height above the wall layer, in l0 (compressed toward it)
    for (std::size_t k = 0; k < sz; ++k) {
        u[k] = kind[k] == kFluid ? U : 0;
        if (kind[k] == kFluid) y[k] = 3 * l0 + h * l0;  // stays in its cell: the list holds
    }
    const CubicWeight w(4 * l0);
    const LatticeConstants c = square_lattice_constants(w, l0);
    const Real grad = kDim / c.n0, lap = 2 * kDim / (c.lambda * c.n0);
    std::vector<Real> lu(sz), lv(sz), a(sz), b(sz), d(sz), nut(sz, 0), gx(sz), gy(sz), ax(sz),
        ay(sz);
    // nu_t from the film's shear (the engine's previous step: the same state here).
    VelocityDerivatives first{lu.data(), lv.data(), a.data(), b.data(), d.data()};
    velocity_derivatives(n, lat.x(), lat.y(), u.data(), v.data(), kind, lat.cells.view(), w, lap,
                         grad, first);
    sps_eddy_viscosity(n, kind, a.data(), b.data(), d.data(), cs, l0, nut.data());
    {
        VelocityDerivatives out{lu.data(), lv.data(), a.data(), b.data(), d.data()};
        out.nut = nut.data();
        out.kind_real = kind_real.data();
        out.gx_nut = gx.data();
        out.gy_nut = gy.data();
        velocity_derivatives(n, lat.x(), lat.y(), u.data(), v.data(), kind, lat.cells.view(), w,
                             lap, grad, out);
        sps_acceleration(n, kind, a.data(), b.data(), d.data(), gx.data(), gy.data(), ax.data(),
                         ay.data());
        int checked = 0;
        for (Index i = 0; i < n; ++i) {
            if (kind[i] != kFluid || lat.x()[i] < 5 * l0 || lat.x()[i] > 18 * l0) continue;
            const auto k = static_cast<std::size_t>(i);
            ASSERT_GT(nut[k], 50 * nu);  // the SPS term dominates the laminar one
            const Real total = (nu + nut[k]) * lu[k] + ax[k];
            EXPECT_LT(total, 0) << "x = " << lat.x()[i];
            ++checked;
        }
        EXPECT_EQ(checked, 14);
    }
}

TEST(Sps, WallsGetNoEddyViscosity) {
    const std::int32_t kind[2] = {kWall, kDummy};
    const Real g[2] = {1, 1};
    Real nut[2] = {5, 5};
    sps_eddy_viscosity(2, kind, g, g, g, 0.15, 0.01, nut);
    EXPECT_EQ(nut[0], 0.0);
    EXPECT_EQ(nut[1], 0.0);
}

}  // namespace wcmps::kernels
