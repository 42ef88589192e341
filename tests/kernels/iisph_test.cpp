// SPDX-License-Identifier: MIT
#include "kernels/iisph.hpp"

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"
#include "kernels/kinds.hpp"
#include "kernels/linear/iisph_jacobi.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

namespace wcmps::kernels::iisph {

namespace {

constexpr Real kL0 = 0.01;    // particle spacing [m]
constexpr Real kRho0 = 1000;  // [kg/m^3]
constexpr Real kG = 9.81;     // [m/s^2]

/// Particles of any kind on integer lattice sites (a l0, b l0), optionally jittered, sorted by
/// cell with a cell size of the kernel support 2h (h = l0 as in method.md §5: support 2 l0).
struct Scene {
    CubicSpline2D w{kL0};
    ParticleStore s;
    CellGrid grid;
    CellList cl;
    Params prm;

    Scene() {
        prm.rho0 = kRho0;
        prm.mass = calibrated_mass(w.h, kL0, kRho0);
        prm.dt = 1e-3;
        prm.omega = 0.5;
        prm.cell_size = w.support;
    }
    void add(Kind k, Real a, Real b) { s.append(k, a * kL0, b * kL0, k == Kind::Fluid ? -1 : 0); }
    /// Fluid nx x ny at sites (0..nx-1, 0..ny-1); `layers` of boundary below it and beside it
    /// (from x = -layers to nx - 1 + layers, up to row `wall_top`), the first layer Wall, the
    /// others Dummy. No side walls if `sides` is false.
    void tank(int nx, int ny, int layers, int wall_top, bool sides) {
        for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a)
                add(Kind::Fluid, a, b);
        const int lo = sides ? -layers : 0, hi = sides ? nx - 1 + layers : nx - 1;
        for (int b = -layers; b <= (sides ? wall_top : -1); ++b)
            for (int a = lo; a <= hi; ++a) {
                if (b >= 0 && a >= 0 && a < nx) continue;  // fluid
                const int depth =
                    std::max({b < 0 ? -b : 0, a < 0 ? -a : 0, a >= nx ? a - nx + 1 : 0});
                add(depth == 1 ? Kind::Wall : Kind::Dummy, a, b);
            }
    }
    void jitter(Real amount, unsigned seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<Real> d(-amount * kL0, amount * kL0);
        for (Index i = 0; i < n(); ++i) {
            s.data(RealField::X)[i] += d(rng);
            s.data(RealField::Y)[i] += d(rng);
        }
    }
    void sort() {
        Real x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
        for (Index i = 0; i < n(); ++i) {
            x0 = std::min(x0, x()[i]);
            x1 = std::max(x1, x()[i]);
            y0 = std::min(y0, y()[i]);
            y1 = std::max(y1, y()[i]);
        }
        const Real c = prm.cell_size;
        grid = CellGrid(x0 - c, y0 - c, x1 + c, y1 + c, c, CellOrder::Morton);
        const BinResult r =
            cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y), true);
        ASSERT_TRUE(r.outside.empty());
    }
    Index n() const { return s.size(); }
    std::size_t un() const { return static_cast<std::size_t>(n()); }
    const Real* x() const { return s.data(RealField::X); }
    const Real* y() const { return s.data(RealField::Y); }
    /// The kinds as Real, as the kernels read them (kernels/kinds.hpp), from the current ones.
    const Real* kind() const {
        kind_real.resize(un());
        kinds_as_real(n(), s.data(IntField::Kind), kind_real.data());
        return kind_real.data();
    }
    bool fluid(Index i) const { return s.data(IntField::Kind)[i] == kFluid; }
    mutable std::vector<Real> kind_real;
    /// Lattice site of particle i (unjittered scenes).
    int site_x(Index i) const { return static_cast<int>(std::lround(x()[i] / kL0)); }
    int site_y(Index i) const { return static_cast<int>(std::lround(y()[i] / kL0)); }
    std::vector<Real> zeros() const { return std::vector<Real>(un(), 0.0); }
};

/// Everything of one IISPH pressure solve, with the scratch arrays.
struct Solve {
    std::vector<Real> vb, rho, u, v, dx, dy, radv, aii, sx, sy, err, ptmp, p, ax, ay;
    SolveStats st;

    /// Steps 1-9 for the scene at rest with v_adv = v + dt g (v = 0 for everything).
    void run(const Scene& sc, const SolveControl& ctl, std::vector<Real> p_old = {}) {
        const Index n = sc.n();
        vb = rho = u = v = dx = dy = radv = aii = sx = sy = err = ptmp = ax = ay = sc.zeros();
        p = p_old.empty() ? sc.zeros() : p_old;
        for (Index i = 0; i < n; ++i)
            v[static_cast<std::size_t>(i)] = sc.fluid(i) ? -kG * sc.prm.dt : 0.0;  // step 3
        const CellListView cv = sc.cl.view();
        boundary_volume(n, sc.x(), sc.y(), sc.kind(), cv, sc.w, sc.prm, vb.data());
        density(n, sc.x(), sc.y(), sc.kind(), vb.data(), cv, sc.w, sc.prm, rho.data());
        advection_terms(n, sc.x(), sc.y(), u.data(), v.data(), sc.kind(), vb.data(), rho.data(), cv,
                        sc.w, sc.prm, dx.data(), dy.data(), radv.data());
        a_ii(n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data(), dx.data(), dy.data(), cv, sc.w,
             sc.prm, aii.data());
        st = solve_pressure({n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data()},
                            {dx.data(), dy.data(), radv.data(), aii.data()}, cv, sc.w, sc.prm, ctl,
                            {sx.data(), sy.data(), err.data()}, ptmp.data(), p.data());
        pressure_acceleration(n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data(), p.data(), cv,
                              sc.w, sc.prm, ax.data(), ay.data());
    }
};

/// grad_i W_ij [1/m^3] by brute force.
void grad_w(const CubicSpline2D& w, Real xi, Real yi, Real xj, Real yj, Real& gx, Real& gy) {
    const Real rx = xi - xj, ry = yi - yj;
    const Real f = w.grad_factor(rx * rx + ry * ry);
    gx = f * rx;
    gy = f * ry;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. The kernel
// ---------------------------------------------------------------------------------------------

TEST(IisphKernel, CubicSplineHasMonaghanValuesAndIntegratesToOne) {
    const Real h = 0.013;
    const CubicSpline2D w(h);
    const Real sigma = 10.0 / (7.0 * M_PI * h * h);
    EXPECT_DOUBLE_EQ(w.sigma, sigma);
    EXPECT_DOUBLE_EQ(w.masked(0.0), sigma);  // self included, unlike the MPS weights
    EXPECT_NEAR(w.masked(0.25 * h * h), sigma * 0.71875, 1e-12 * sigma);  // q = 1/2
    EXPECT_NEAR(w.masked(h * h), sigma / 4, 1e-12 * sigma);               // q = 1
    EXPECT_NEAR(w.masked(2.25 * h * h), sigma / 32, 1e-12 * sigma);       // q = 3/2
    EXPECT_EQ(w.masked(4 * h * h), 0.0);                                  // q = 2
    EXPECT_EQ(w.masked(9 * h * h), 0.0);
    for (int k = 0; k <= 400; ++k) {
        const Real r = 2.1 * h * k / 400;
        EXPECT_NEAR(w.masked(r * r), w.of_r(r), 1e-12 * sigma) << "r/h = " << r / h;
    }
    // Integral over the plane: midpoint sum on a lattice of spacing d = h/32 (error ~ (d/h)^4).
    const Real d = h / 32;
    Real s = 0;
    for (int a = -70; a <= 70; ++a)
        for (int b = -70; b <= 70; ++b) {
            const Real rx = (a + 0.5) * d, ry = (b + 0.5) * d;
            s += w.masked(rx * rx + ry * ry);
        }
    std::printf("  integral of W (d = h/32): 1 %+.3e\n", s * d * d - 1);
    EXPECT_NEAR(s * d * d, 1.0, 1e-6);
    // On the particle lattice itself (d = l0 = h) the sum is 1.00086/l0^2: the calibrated mass.
    const Real sum_l0 = kRho0 / calibrated_mass(h, h, kRho0);
    std::printf("  lattice sum at l0 = h: sum_j W l0^2 = %.6f\n", sum_l0 * h * h);
    EXPECT_NEAR(sum_l0 * h * h, 10.0 / (7.0 * M_PI) * (2.0 + std::pow(2.0 - std::sqrt(2.0), 3)),
                1e-12);
}

TEST(IisphKernel, GradientFactorIsTheDerivativeOfW) {
    const Real h = 0.02;
    const CubicSpline2D w(h);
    const Real scale = w.sigma / (h * h);  // |grad_factor| <= 3 sigma/h^2
    EXPECT_EQ(w.grad_factor(0.0), 0.0);
    EXPECT_EQ(w.grad_factor(4 * h * h), 0.0);
    EXPECT_EQ(w.grad_factor(5 * h * h), 0.0);
    // Both branches meet at q = 1 (W is C^2): -3/4 sigma/h^2.
    EXPECT_NEAR(w.grad_factor(h * h * (1 - 1e-12)), -0.75 * scale, 1e-9 * scale);
    EXPECT_NEAR(w.grad_factor(h * h * (1 + 1e-12)), -0.75 * scale, 1e-9 * scale);
    Real worst = 0;
    for (int k = 1; k < 200; ++k) {
        const Real r = 2 * h * k / 200;
        const Real e = 1e-6 * h;
        const Real fd = (w.of_r(r + e) - w.of_r(r - e)) / (2 * e) / r;
        const Real g = w.grad_factor(r * r);
        worst = std::max(worst, std::abs(g - fd) / scale);
        EXPECT_NEAR(g, fd, 1e-7 * scale) << "r/h = " << r / h;
        EXPECT_LT(g, 0.0);  // W decreases
    }
    std::printf("  max |grad_factor - FD| = %.2e sigma/h^2\n", worst);
}

// ---------------------------------------------------------------------------------------------
// 2. Boundary volume (Akinci 2012)
// ---------------------------------------------------------------------------------------------

TEST(IisphBoundary, VolumeIsTheInverseBoundaryKernelSum) {
    // A 3-layer flat wall 40 l0 long and, apart from it, a 20 x 20 wall block.
    Scene sc;
    for (int b = -3; b <= -1; ++b)
        for (int a = 0; a < 40; ++a)
            sc.add(b == -1 ? Kind::Wall : Kind::Dummy, a, b);
    for (int b = 0; b < 20; ++b)
        for (int a = 0; a < 20; ++a)
            sc.add(Kind::Dummy, a + 60, b);
    sc.add(Kind::Fluid, 20, 1);  // a fluid particle in range of the wall changes nothing
    sc.sort();
    std::vector<Real> vb = sc.zeros();
    boundary_volume(sc.n(), sc.x(), sc.y(), sc.kind(), sc.cl.view(), sc.w, sc.prm, vb.data());

    const Real sl = 10.0 / (7.0 * M_PI);                       // sigma l0^2 at h = l0
    const Real wd = 0.25 * std::pow(2.0 - std::sqrt(2.0), 3);  // W(sqrt2 l0) / sigma
    const Real v_full = kL0 * kL0 / (sl * (2.0 + 4.0 * wd));   // complete lattice support
    const Real v_face = kL0 * kL0 / (sl * (1.75 + 2.0 * wd));  // half-space (top/bottom layer)
    std::printf("  V_b: interior %.5f l0^2, wall face layer %.5f l0^2\n", v_full / (kL0 * kL0),
                v_face / (kL0 * kL0));
    int n_full = 0, n_face = 0;
    for (Index i = 0; i < sc.n(); ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        if (sc.fluid(i)) {
            EXPECT_EQ(vb[k], 0.0);
            continue;
        }
        // Against the brute-force sum over all boundary particles.
        Real s = 0;
        for (Index j = 0; j < sc.n(); ++j)
            if (!sc.fluid(j)) {
                const Real dx = sc.x()[j] - sc.x()[i], dy = sc.y()[j] - sc.y()[i];
                s += sc.w.of_r(std::sqrt(dx * dx + dy * dy));
            }
        EXPECT_NEAR(vb[k] * s, 1.0, 1e-12);
        const int a = sc.site_x(i), b = sc.site_y(i);
        const bool away_x = (a >= 2 && a <= 37) || (a >= 62 && a <= 77);
        if (away_x && (b == -1 || b == -3)) {  // the two face layers of the flat wall
            EXPECT_NEAR(vb[k], v_face, 1e-12 * v_face);
            ++n_face;
        }
        if (away_x && (b == -2 || (a >= 62 && b >= 2 && b <= 17))) {  // full support
            EXPECT_NEAR(vb[k], v_full, 1e-12 * v_full);
            // ... which is l0^2 to the accuracy of the lattice sum of W (0.09 %).
            EXPECT_NEAR(vb[k] / (kL0 * kL0), 1.0, 1e-3);
            ++n_full;
        }
    }
    EXPECT_EQ(n_face, 2 * 36);
    EXPECT_EQ(n_full, 36 + 16 * 16);
}

// ---------------------------------------------------------------------------------------------
// 3. Density
// ---------------------------------------------------------------------------------------------

TEST(IisphDensity, CalibratedMassGivesRho0InTheInteriorAndAkinciCompletesTheWall) {
    // Fluid 30 x 10 over a 3-layer floor that reaches 4 l0 beyond the fluid on both sides.
    Scene sc;
    for (int b = 0; b < 10; ++b)
        for (int a = 0; a < 30; ++a)
            sc.add(Kind::Fluid, a, b);
    for (int b = -3; b <= -1; ++b)
        for (int a = -4; a < 34; ++a)
            sc.add(b == -1 ? Kind::Wall : Kind::Dummy, a, b);
    sc.sort();
    std::vector<Real> vb = sc.zeros(), rho = sc.zeros(), rho_nowall = sc.zeros();
    const CellListView cv = sc.cl.view();
    boundary_volume(sc.n(), sc.x(), sc.y(), sc.kind(), cv, sc.w, sc.prm, vb.data());
    density(sc.n(), sc.x(), sc.y(), sc.kind(), vb.data(), cv, sc.w, sc.prm, rho.data());
    const std::vector<Real> zero = sc.zeros();  // no Akinci term: V_b = 0
    density(sc.n(), sc.x(), sc.y(), sc.kind(), zero.data(), cv, sc.w, sc.prm, rho_nowall.data());

    // The first fluid row sees the wall's face layer (V_b = 1.188 l0^2, see the boundary test)
    // at l0 (below) and sqrt(2) l0 (diagonals): expected rho = rho0 (fluid part + wall part).
    const Real sl = 10.0 / (7.0 * M_PI), wd = 0.25 * std::pow(2.0 - std::sqrt(2.0), 3);
    const Real full = 2.0 + 4.0 * wd, below = 0.25 + 2.0 * wd;  // sums of W / sigma
    const Real v_face = 1.0 / (sl * (1.75 + 2.0 * wd));         // [l0^2]
    const Real row0 = (full - below) / full + v_face * sl * below;
    std::printf("  first fluid row: rho/rho0 = %.5f with the Akinci term, %.5f without\n", row0,
                (full - below) / full);
    int n0 = 0, n_in = 0;
    for (Index i = 0; i < sc.n(); ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        if (!sc.fluid(i)) {
            EXPECT_EQ(rho[k], kRho0);
            continue;
        }
        const int a = sc.site_x(i), b = sc.site_y(i);
        if (a < 2 || a > 27 || b > 7) continue;  // lateral edges and free surface: incomplete
        if (b == 0) {
            EXPECT_NEAR(rho[k] / kRho0, row0, 1e-12);
            // Close to rho0 only thanks to the boundary term: within 3.5 % because the face
            // layer has no boundary neighbours above it, so its V_b (1.188 l0^2) over-weights it
            // (+3.0 %); without the term the row would lack 16 %.
            EXPECT_NEAR(rho[k] / kRho0, 1.0, 0.035);
            EXPECT_LT(rho_nowall[k] / kRho0, 0.85);
            EXPECT_LT(std::abs(rho[k] - kRho0), 0.25 * std::abs(rho_nowall[k] - kRho0));
            ++n0;
        } else {
            // Beyond the wall's reach (>= 2 l0 = 2h): the interior lattice value, exactly rho0.
            EXPECT_NEAR(rho[k] / kRho0, 1.0, 1e-12);
            ++n_in;
        }
    }
    EXPECT_EQ(n0, 26);
    EXPECT_EQ(n_in, 26 * 7);
}

// ---------------------------------------------------------------------------------------------
// The algebra: the Jacobi residual is the density change that the pressure acceleration makes.
// ---------------------------------------------------------------------------------------------

TEST(IisphAlgebra, TermsMatchBruteForceAndTheResidualIsTheDensityChangeOfThePressureForce) {
    // Jittered fluid block over and beside a 3-layer wall, random v_adv and a random pressure:
    //   rho_adv_i + a_ii p_i + sigma_i  ==  rho_adv_i + dt^2 [ sum_j m (a_i - a_j).grad W_ij
    //                                         + sum_b Psi_b a_i.grad W_ib ]       (a = a^p of p)
    // i.e. the IISPH splitting of (A p)_i into a_ii p_i + sigma_i is exact (method.md §5 7-9).
    Scene sc;
    sc.tank(14, 10, 3, 12, true);
    sc.jitter(0.2, 11);
    sc.sort();
    const Index n = sc.n();
    const std::size_t un = sc.un();
    std::mt19937 rng(5);
    std::uniform_real_distribution<Real> uvel(-0.5, 0.5), up(0.0, 2000.0);
    std::vector<Real> u = sc.zeros(), v = sc.zeros(), p = sc.zeros();
    for (std::size_t i = 0; i < un; ++i) {
        u[i] = uvel(rng);  // boundary velocities too (a moving wall)
        v[i] = uvel(rng);
        p[i] = sc.fluid(static_cast<Index>(i)) ? up(rng) : 1e30;  // boundary p must be ignored
    }
    const Params& prm = sc.prm;
    const Real m = prm.mass, dt = prm.dt;
    std::vector<Real> vb = sc.zeros(), rho = sc.zeros(), dx = sc.zeros(), dy = sc.zeros(),
                      radv = sc.zeros(), aii = sc.zeros(), sx = sc.zeros(), sy = sc.zeros(),
                      err = sc.zeros(), pout = sc.zeros(), ax = sc.zeros(), ay = sc.zeros();
    const CellListView cv = sc.cl.view();
    boundary_volume(n, sc.x(), sc.y(), sc.kind(), cv, sc.w, prm, vb.data());
    density(n, sc.x(), sc.y(), sc.kind(), vb.data(), cv, sc.w, prm, rho.data());
    advection_terms(n, sc.x(), sc.y(), u.data(), v.data(), sc.kind(), vb.data(), rho.data(), cv,
                    sc.w, prm, dx.data(), dy.data(), radv.data());
    a_ii(n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data(), dx.data(), dy.data(), cv, sc.w, prm,
         aii.data());
    // The signed error, from which sigma_i is recovered below; the absolute measure (the
    // engine's default stop test) must be its absolute value, and leave p alone.
    Params signed_prm = prm;
    signed_prm.absolute_error = false;
    jacobi_iteration({n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data()},
                     {dx.data(), dy.data(), radv.data(), aii.data()}, p.data(), cv, sc.w,
                     signed_prm, {sx.data(), sy.data(), err.data()}, pout.data());
    {
        std::vector<Real> err_abs = sc.zeros(), pout_abs = sc.zeros();
        Params abs_prm = prm;
        abs_prm.absolute_error = true;
        jacobi_iteration({n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data()},
                         {dx.data(), dy.data(), radv.data(), aii.data()}, p.data(), cv, sc.w,
                         abs_prm, {sx.data(), sy.data(), err_abs.data()}, pout_abs.data());
        int negative = 0;
        for (std::size_t i = 0; i < un; ++i) {
            EXPECT_EQ(err_abs[i], std::abs(err[i]));
            EXPECT_EQ(pout_abs[i], pout[i]);
            negative += err[i] < 0 ? 1 : 0;
        }
        EXPECT_GT(negative, 0);  // the scene has expanding particles: the two measures differ
    }
    pressure_acceleration(n, sc.x(), sc.y(), sc.kind(), vb.data(), rho.data(), p.data(), cv, sc.w,
                          prm, ax.data(), ay.data());

    // Brute force (all pairs, no cell list) of density, d_ii, rho_adv, a_ii and a^p.
    auto c_of = [&](std::size_t j) { return sc.fluid(static_cast<Index>(j)) ? m : kRho0 * vb[j]; };
    std::vector<Real> bax(un, 0), bay(un, 0);
    Real aii_min = 0, aii_max = -1e300;
    for (std::size_t i = 0; i < un; ++i) {
        if (!sc.fluid(static_cast<Index>(i))) continue;
        Real r = 0, gx = 0, gy = 0, dv = 0, fx = 0, fy = 0;
        for (std::size_t j = 0; j < un; ++j) {
            const Real rx = sc.x()[i] - sc.x()[j], ry = sc.y()[i] - sc.y()[j];
            Real wx, wy;
            grad_w(sc.w, sc.x()[i], sc.y()[i], sc.x()[j], sc.y()[j], wx, wy);
            const Real c = c_of(j);
            r += c * sc.w.of_r(std::sqrt(rx * rx + ry * ry));
            gx += c * wx;
            gy += c * wy;
            dv += c * ((u[i] - u[j]) * wx + (v[i] - v[j]) * wy);
            const Real pc = sc.fluid(static_cast<Index>(j))
                                ? m * (p[i] / (rho[i] * rho[i]) + p[j] / (rho[j] * rho[j]))
                                : c * p[i] / (rho[i] * rho[i]);
            fx -= pc * wx;
            fy -= pc * wy;
        }
        EXPECT_NEAR(rho[i], r, 1e-12 * kRho0);
        const Real k = -dt * dt / (rho[i] * rho[i]);
        EXPECT_NEAR(dx[i], k * gx, 1e-12 * std::abs(k) * (std::abs(gx) + std::abs(gy) + 1e3));
        EXPECT_NEAR(dy[i], k * gy, 1e-12 * std::abs(k) * (std::abs(gx) + std::abs(gy) + 1e3));
        EXPECT_NEAR(radv[i], r + dt * dv, 1e-12 * kRho0);
        bax[i] = fx;
        bay[i] = fy;
        EXPECT_NEAR(ax[i], fx, 1e-10 * (std::abs(fx) + std::abs(fy) + kG));
        EXPECT_NEAR(ay[i], fy, 1e-10 * (std::abs(fx) + std::abs(fy) + kG));
        EXPECT_LT(aii[i], 0.0);
        aii_min = std::min(aii_min, aii[i]);
        aii_max = std::max(aii_max, aii[i]);
    }
    // The density change of the pressure acceleration a^p (brute force) against a_ii p + sigma,
    // which the Jacobi iteration reports through err and p_out:
    //   a_ii p_in + sigma = err + rho0 - rho_adv - a_ii (p_out - p_in).
    Real worst = 0, scale = 0;
    for (std::size_t i = 0; i < un; ++i) {
        if (!sc.fluid(static_cast<Index>(i))) {
            EXPECT_EQ(pout[i], 0.0);
            continue;
        }
        Real dr = 0;
        for (std::size_t j = 0; j < un; ++j) {
            Real wx, wy;
            grad_w(sc.w, sc.x()[i], sc.y()[i], sc.x()[j], sc.y()[j], wx, wy);
            const bool fj = sc.fluid(static_cast<Index>(j));
            const Real rx = fj ? bax[i] - bax[j] : bax[i], ry = fj ? bay[i] - bay[j] : bay[i];
            dr += c_of(j) * (rx * wx + ry * wy);
        }
        dr *= dt * dt;
        const Real sigma = err[i] + kRho0 - radv[i] - aii[i] * pout[i];
        const Real ap = aii[i] * p[i] + sigma;
        worst = std::max(worst, std::abs(ap - dr));
        scale = std::max(scale, std::abs(dr));
        EXPECT_NEAR(ap, dr, 1e-9 * (std::abs(dr) + 1.0)) << "i = " << i;
        // The relaxed Jacobi update (omega = 0.5) with the clamp.
        const Real expect = std::max(0.0, 0.5 * p[i] + 0.5 / aii[i] * (kRho0 - radv[i] - sigma));
        EXPECT_NEAR(pout[i], expect, 1e-9 * (p[i] + std::abs(expect) + 1.0));
    }
    std::printf("  (A p)_i: max |a_ii p + sigma - brute force| = %.2e kg/m^3 of max %.2f\n", worst,
                scale);
    std::printf("  a_ii in [%.3f, %.3f] dt^2/h^2\n", aii_min * sc.w.h * sc.w.h / (dt * dt),
                aii_max * sc.w.h * sc.w.h / (dt * dt));
}

TEST(IisphAlgebra, FluidPressureForcesConserveMomentum) {
    // Without boundaries the pair forces m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij are
    // antisymmetric: the total sum_i m a_i^p vanishes to round-off.
    Scene sc;
    for (int b = 0; b < 12; ++b)
        for (int a = 0; a < 12; ++a)
            sc.add(Kind::Fluid, a, b);
    sc.jitter(0.3, 2);
    sc.sort();
    std::mt19937 rng(9);
    std::uniform_real_distribution<Real> up(0.0, 3000.0);
    std::vector<Real> p = sc.zeros(), vb = sc.zeros(), rho = sc.zeros(), ax = sc.zeros(),
                      ay = sc.zeros();
    for (Real& q : p)
        q = up(rng);
    const CellListView cv = sc.cl.view();
    density(sc.n(), sc.x(), sc.y(), sc.kind(), vb.data(), cv, sc.w, sc.prm, rho.data());
    pressure_acceleration(sc.n(), sc.x(), sc.y(), sc.kind(), vb.data(), rho.data(), p.data(), cv,
                          sc.w, sc.prm, ax.data(), ay.data());
    Real fx = 0, fy = 0, mag = 0;
    for (std::size_t i = 0; i < sc.un(); ++i) {
        fx += sc.prm.mass * ax[i];
        fy += sc.prm.mass * ay[i];
        mag += sc.prm.mass * (std::abs(ax[i]) + std::abs(ay[i]));
    }
    EXPECT_GT(mag, 0.0);
    EXPECT_NEAR(fx / mag, 0.0, 1e-13);
    EXPECT_NEAR(fy / mag, 0.0, 1e-13);
}

TEST(IisphViscosity, XsphLeavesARigidTranslationAloneAndConservesMomentum) {
    // du_i = -c sum_j (m/rho_j) (u_i - u_j) W_ij: zero for a uniform velocity; with equal
    // densities the pair terms are antisymmetric, so sum_i m du_i = 0 to round-off. On a pair
    // at distance l0 (no other neighbour) it is -c (m/rho) (u_i - u_j) W(l0) exactly.
    Scene sc;
    for (int b = 0; b < 10; ++b)
        for (int a = 0; a < 10; ++a)
            sc.add(Kind::Fluid, a, b);
    sc.add(Kind::Wall, -1, 0);  // boundary neighbours do not take part
    sc.jitter(0.3, 4);
    sc.sort();
    const CellListView cv = sc.cl.view();
    std::vector<Real> u(sc.un(), 0.7), v(sc.un(), -0.2), rho(sc.un(), kRho0), du = sc.zeros(),
                                                                              dv = sc.zeros();
    xsph_velocity_change(sc.n(), sc.x(), sc.y(), u.data(), v.data(), sc.kind(), rho.data(), cv,
                         sc.w, sc.prm, 0.05, du.data(), dv.data());
    for (std::size_t i = 0; i < sc.un(); ++i) {
        EXPECT_EQ(du[i], 0.0);
        EXPECT_EQ(dv[i], 0.0);
    }
    std::mt19937 rng(5);
    std::uniform_real_distribution<Real> d(-1.0, 1.0);
    for (std::size_t i = 0; i < sc.un(); ++i) {
        u[i] = d(rng);
        v[i] = d(rng);
    }
    xsph_velocity_change(sc.n(), sc.x(), sc.y(), u.data(), v.data(), sc.kind(), rho.data(), cv,
                         sc.w, sc.prm, 0.05, du.data(), dv.data());
    Real px = 0, py = 0, mag = 0;
    for (std::size_t i = 0; i < sc.un(); ++i) {
        px += du[i];
        py += dv[i];
        mag += std::abs(du[i]) + std::abs(dv[i]);
    }
    EXPECT_GT(mag, 0.0);
    EXPECT_NEAR(px / mag, 0.0, 1e-14);
    EXPECT_NEAR(py / mag, 0.0, 1e-14);

    Scene pair;
    pair.add(Kind::Fluid, 0, 0);
    pair.add(Kind::Fluid, 1, 0);
    pair.sort();
    std::vector<Real> u2 = {1.0, 0.0}, v2 = {0.0, 0.0}, r2(2, kRho0), du2(2), dv2(2);
    // The sort may have swapped the two: set u from the positions.
    if (pair.x()[0] > pair.x()[1]) std::swap(u2[0], u2[1]);
    xsph_velocity_change(pair.n(), pair.x(), pair.y(), u2.data(), v2.data(), pair.kind(), r2.data(),
                         pair.cl.view(), pair.w, pair.prm, 0.05, du2.data(), dv2.data());
    const Real w1 = pair.w.masked(kL0 * kL0);
    const std::size_t left = pair.x()[0] < pair.x()[1] ? 0 : 1;
    EXPECT_NEAR(du2[left], -0.05 * pair.prm.mass / kRho0 * w1, 1e-15);
    EXPECT_NEAR(du2[1 - left], 0.05 * pair.prm.mass / kRho0 * w1, 1e-15);
}

TEST(IisphAlgebra, RejectsACellSmallerThanTheSupportAndBadParameters) {
    Scene sc;
    sc.add(Kind::Fluid, 0, 0);
    sc.sort();
    std::vector<Real> a = sc.zeros(), b = sc.zeros();
    Params prm = sc.prm;
    prm.cell_size = 0.99 * sc.w.support;
    EXPECT_THROW(boundary_volume(1, sc.x(), sc.y(), sc.kind(), sc.cl.view(), sc.w, prm, a.data()),
                 std::invalid_argument);
    prm = sc.prm;
    prm.mass = 0;
    EXPECT_THROW(density(1, sc.x(), sc.y(), sc.kind(), a.data(), sc.cl.view(), sc.w, prm, b.data()),
                 std::invalid_argument);
    prm = sc.prm;
    EXPECT_NO_THROW(
        density(1, sc.x(), sc.y(), sc.kind(), a.data(), sc.cl.view(), sc.w, prm, b.data()));
    // An isolated particle: a_ii = 0, so p = 0 (method.md §5 step 8).
    Solve s;
    s.run(sc, {});
    EXPECT_EQ(s.aii[0], 0.0);
    EXPECT_EQ(s.p[0], 0.0);
    EXPECT_DOUBLE_EQ(s.rho[0], calibrated_mass(kL0, kL0, kRho0) * sc.w.sigma);
}

// ---------------------------------------------------------------------------------------------
// Why a single step cannot be hydrostatic on a lattice: the SPH divergence of step 5 is blind
// to the odd-even (row-alternating) mode.
// ---------------------------------------------------------------------------------------------

TEST(IisphAdvection, DivergenceIsConsistentButBlindToTheOddEvenMode) {
    Scene sc;
    for (int b = 0; b < 16; ++b)
        for (int a = 0; a < 16; ++a)
            sc.add(Kind::Fluid, a, b);
    sc.sort();
    const CellListView cv = sc.cl.view();
    std::vector<Real> vb = sc.zeros(), rho = sc.zeros(), u = sc.zeros(), v = sc.zeros(),
                      dx = sc.zeros(), dy = sc.zeros(), radv = sc.zeros();
    density(sc.n(), sc.x(), sc.y(), sc.kind(), vb.data(), cv, sc.w, sc.prm, rho.data());
    // (a) Uniform compression v = -alpha y: rho_adv - rho = dt rho0 alpha kappa with the lattice
    // factor kappa = -(m/rho0) sum_j F_ij (y_i - y_j)^2 (1 in the continuum).
    const Real alpha = 2.0;  // [1/s]
    for (Index i = 0; i < sc.n(); ++i)
        v[static_cast<std::size_t>(i)] = -alpha * sc.y()[i];
    advection_terms(sc.n(), sc.x(), sc.y(), u.data(), v.data(), sc.kind(), vb.data(), rho.data(),
                    cv, sc.w, sc.prm, dx.data(), dy.data(), radv.data());
    Real kappa = 0;
    for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b)
            kappa -= sc.prm.mass / kRho0 * sc.w.grad_factor((a * a + b * b) * kL0 * kL0) * b * b *
                     kL0 * kL0;
    std::printf("  lattice divergence factor kappa = %.5f\n", kappa);
    EXPECT_NEAR(kappa, 1.0, 0.02);  // the lattice sum at h = l0 is 1.2 % high
    int interior = 0;
    for (Index i = 0; i < sc.n(); ++i) {
        const int a = sc.site_x(i), b = sc.site_y(i);
        if (a < 2 || a > 13 || b < 2 || b > 13) continue;
        const std::size_t k = static_cast<std::size_t>(i);
        EXPECT_NEAR(radv[k] - rho[k], sc.prm.dt * kRho0 * alpha * kappa, 1e-9 * kRho0);
        // d_ii vanishes where the support is complete (sum_j grad W_ij = 0).
        EXPECT_NEAR(dx[k], 0.0, 1e-18);
        EXPECT_NEAR(dy[k], 0.0, 1e-18);
        ++interior;
    }
    EXPECT_EQ(interior, 144);
    // (b) Rows moving alternately up and down at 0.5 m/s: rho_i depends on v_{i+1} - v_{i-1}
    // only, so the interior density does not change at all. A pressure solve therefore cannot
    // see (nor suppress) this mode: the one-step pressure of a still column is odd-even
    // (IisphStillWater), and particles can pair up rows at constant density.
    for (Index i = 0; i < sc.n(); ++i)
        v[static_cast<std::size_t>(i)] = (sc.site_y(i) % 2 == 0) ? 0.5 : -0.5;
    advection_terms(sc.n(), sc.x(), sc.y(), u.data(), v.data(), sc.kind(), vb.data(), rho.data(),
                    cv, sc.w, sc.prm, dx.data(), dy.data(), radv.data());
    for (Index i = 0; i < sc.n(); ++i) {
        const int a = sc.site_x(i), b = sc.site_y(i);
        if (a < 2 || a > 13 || b < 2 || b > 13) continue;
        const std::size_t k = static_cast<std::size_t>(i);
        EXPECT_NEAR(radv[k] - rho[k], 0.0, 1e-9 * kRho0);
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Still water column: one step from rest
// ---------------------------------------------------------------------------------------------

namespace {
/// Independent solution of the one-step IISPH system: the matrix A_ik = d rho_i^{n+1} / d p_k of
///   rho_i^{n+1} = rho_adv_i + dt^2 [ sum_j c_j (a_i - [j fluid] a_j).grad W_ij ],
///   a_i = -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij - sum_b Psi_b p_i/rho_i^2 grad W_ib
/// assembled from brute-force neighbour lists, and the complementarity problem of step 8
/// (p >= 0; rho^{n+1} = rho0 where p > 0, rho^{n+1} <= rho0 where p = 0) solved by projected
/// Gauss-Seidel to round-off. Returns p per particle (0 at boundary particles).
std::vector<Real> reference_pressure(const Scene& sc, const Solve& s, int& sweeps) {
    const std::size_t n = sc.un();
    const Real m = sc.prm.mass, dt = sc.prm.dt;
    std::vector<int> id(n, -1);
    std::vector<std::size_t> fl;
    for (std::size_t i = 0; i < n; ++i)
        if (sc.fluid(static_cast<Index>(i))) {
            id[i] = static_cast<int>(fl.size());
            fl.push_back(i);
        }
    struct Nb {
        std::size_t j;
        Real gx, gy;
    };
    std::vector<std::vector<Nb>> nb(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            Real gx, gy;
            grad_w(sc.w, sc.x()[i], sc.y()[i], sc.x()[j], sc.y()[j], gx, gy);
            if (gx != 0 || gy != 0) nb[i].push_back({j, gx, gy});
        }
    auto c_of = [&](std::size_t j) { return id[j] >= 0 ? m : kRho0 * s.vb[j]; };
    // J_ik = d a_i / d p_k = delta_ik D_i + E_ik (k a fluid neighbour of i).
    std::vector<Real> d_x(n, 0), d_y(n, 0);
    for (const std::size_t i : fl)
        for (const Nb& q : nb[i]) {
            d_x[i] -= c_of(q.j) * q.gx / (s.rho[i] * s.rho[i]);
            d_y[i] -= c_of(q.j) * q.gy / (s.rho[i] * s.rho[i]);
        }
    const std::size_t nf = fl.size();
    std::vector<Real> A(nf * nf, 0);
    auto add_row_of_j = [&](std::size_t r, std::size_t j, Real sgn, Real gx, Real gy) {
        // += sgn (J_j. . g) into row r
        A[r * nf + static_cast<std::size_t>(id[j])] += sgn * (d_x[j] * gx + d_y[j] * gy);
        for (const Nb& q : nb[j])
            if (id[q.j] >= 0) {
                const Real e = -m / (s.rho[q.j] * s.rho[q.j]);  // E_jk = e grad W_jk
                A[r * nf + static_cast<std::size_t>(id[q.j])] += sgn * e * (q.gx * gx + q.gy * gy);
            }
    };
    for (const std::size_t i : fl) {
        const std::size_t r = static_cast<std::size_t>(id[i]);
        for (const Nb& q : nb[i]) {
            const Real c = dt * dt * c_of(q.j);
            add_row_of_j(r, i, c, q.gx, q.gy);
            if (id[q.j] >= 0) add_row_of_j(r, q.j, -c, q.gx, q.gy);
        }
    }
    // Sparse rows, then projected Gauss-Seidel.
    std::vector<std::vector<std::pair<std::size_t, Real>>> row(nf);
    for (std::size_t r = 0; r < nf; ++r)
        for (std::size_t k = 0; k < nf; ++k)
            if (A[r * nf + k] != 0) row[r].push_back({k, A[r * nf + k]});
    std::vector<Real> p(nf, 0), b(nf);
    for (std::size_t r = 0; r < nf; ++r)
        b[r] = kRho0 - s.radv[fl[r]];
    for (sweeps = 1; sweeps <= 200000; ++sweeps) {
        Real change = 0, big = 1;
        for (std::size_t r = 0; r < nf; ++r) {
            Real ap = 0;
            for (const auto& [k, a] : row[r])
                ap += a * p[k];
            const Real diag = A[r * nf + r];
            const Real q = std::max(0.0, p[r] + (b[r] - ap) / diag);
            change = std::max(change, std::abs(q - p[r]));
            big = std::max(big, q);
            p[r] = q;
        }
        if (change < 1e-13 * big) break;
    }
    // The complementarity conditions hold to round-off.
    for (std::size_t r = 0; r < nf; ++r) {
        Real ap = 0;
        for (const auto& [k, a] : row[r])
            ap += a * p[k];
        const Real pred = s.radv[fl[r]] + ap;  // rho^{n+1}
        if (p[r] > 0)
            EXPECT_NEAR(pred, kRho0, 1e-6);
        else
            EXPECT_LE(pred, kRho0 + 1e-6);
    }
    std::vector<Real> out(n, 0);
    for (std::size_t r = 0; r < nf; ++r)
        out[fl[r]] = p[r];
    return out;
}
/// Mean vertical pressure acceleration over interior fluid sites (4..15 x 4..15) and the total
/// vertical pressure force of the fluid over its weight (fluid-fluid forces cancel, so this is
/// what the walls carry).
void report_balance(const Scene& sc, const Solve& s) {
    Real ay = 0, fy = 0, mass = 0;
    int k = 0;
    for (Index i = 0; i < sc.n(); ++i) {
        if (!sc.fluid(i)) continue;
        const std::size_t u = static_cast<std::size_t>(i);
        fy += sc.prm.mass * s.ay[u];
        mass += sc.prm.mass;
        const int a = sc.site_x(i), b = sc.site_y(i);
        if (a >= 4 && a <= 15 && b >= 4 && b <= 15) {
            ay += s.ay[u];
            ++k;
        }
    }
    std::printf("  interior mean a_y^p = %.3f m/s^2 (g = %.2f); total force / weight = %.3f\n",
                ay / k, kG, fy / (mass * kG));
}
}  // namespace

TEST(IisphStillWater, OneStepFromRestConvergesToTheSolutionOfTheIisphSystem) {
    // 20 x 20 fluid particles at rest on the lattice, 3 wall layers below and beside (the first
    // fluid row and column l0 from the wall face), v_adv = dt g, dt = 1e-3 s, p(t - dt) = 0.
    Scene sc;
    sc.tank(20, 20, 3, 24, true);
    sc.sort();
    Solve s;
    SolveControl ctl;
    ctl.eta = 1e-4;
    ctl.max_iter = 2000;
    s.run(sc, ctl);
    std::printf("  eta = 1e-4: %d iterations, avg density error %.3e\n", s.st.iterations,
                s.st.avg_density_error);
    EXPECT_TRUE(s.st.converged);
    EXPECT_LE(s.st.avg_density_error, ctl.eta);
    EXPECT_GE(s.st.iterations, ctl.min_iter);
    // The average of err over the compressed particles, recomputed, is what was returned.
    Real sum = 0;
    int count = 0;
    for (std::size_t i = 0; i < sc.un(); ++i)
        if (s.p[i] > 0) {
            sum += s.err[i];
            ++count;
        }
    ASSERT_GT(count, 0);
    EXPECT_NEAR(sum / count / kRho0, s.st.avg_density_error, 1e-15);

    int sweeps = 0;
    const std::vector<Real> ref = reference_pressure(sc, s, sweeps);
    std::printf("  reference (projected Gauss-Seidel on the assembled matrix): %d sweeps\n",
                sweeps);
    std::map<int, std::pair<Real, Real>> centre;  // row -> (p, p_ref) on column 9
    Real wall_excess = 0;
    for (Index i = 0; i < sc.n(); ++i)
        if (sc.fluid(i) && sc.site_x(i) == 9) {
            const std::size_t k = static_cast<std::size_t>(i);
            centre[sc.site_y(i)] = {s.p[k], ref[k]};
            if (sc.site_y(i) == 0) wall_excess = s.rho[k] / kRho0 - 1;
        }
    ASSERT_EQ(centre.size(), 20u);
    for (const auto& [row, pr] : centre)
        std::printf("  row %2d: p = %9.1f Pa, exact one-step %9.1f Pa, rho0 g depth %6.1f Pa\n",
                    row, pr.first, pr.second, kRho0 * kG * (19 - row) * kL0);
    // What one step implies: the exact solution of the same system. The Jacobi result at
    // eta = 1e-4 is within 10 % of it at the bottom (the truncation error of the stopping rule;
    // measured 4.4 %). Both are ~80 times rho0 g H: the first fluid row sits 3.0 % above rho0
    // next to the wall's face layer (IisphDensity), and the step removes that excess at once.
    const auto [p_bottom, p_bottom_ref] = centre[0];
    EXPECT_NEAR(p_bottom / p_bottom_ref, 1.0, 0.10);
    EXPECT_NEAR(wall_excess, 0.030, 0.001);
    EXPECT_GT(p_bottom_ref, 50 * kRho0 * kG * 19 * kL0);
    // The pressure grows with depth on each sublattice of rows of equal parity; between them the
    // odd-even mode (IisphAdvection) gives a zigzag (even rows 5-6 times the odd ones here).
    for (int row = 0; row + 2 < 20; ++row) {
        EXPECT_GT(centre[row].first, centre[row + 2].first) << "row " << row;
        EXPECT_GT(centre[row].second, centre[row + 2].second) << "row " << row;
    }
    EXPECT_EQ(centre[19].first, 0.0);  // free surface: rho < rho0, p clamped to 0
    report_balance(sc, s);
    EXPECT_GT(centre[0].second, 4 * centre[1].second);
}

TEST(IisphStillWater, EquilibriumGapColumnTakesTheFloorFluxOnly) {
    // The wall placed so that the first fluid row has rho = rho0 at rest (gap 1.0528 l0 between
    // the fluid and the wall face at h = l0, found by bisection below): now the only source is
    // the fall towards the floor, dt^2 g per step. The one-step pressure at the bottom is then
    // of the order of rho0 g H (measured 0.6 rho0 g H at eta = 1e-10), not 80 times it.
    auto build = [](Scene& sc, Real gap) {
        for (int b = 0; b < 20; ++b)
            for (int a = 0; a < 20; ++a)
                sc.add(Kind::Fluid, a, b);
        for (int k = 0; k < 3; ++k) {
            const Kind kd = k == 0 ? Kind::Wall : Kind::Dummy;
            for (int a = -3; a < 23; ++a) {
                const Real xa = a < 0 ? -(gap + (-a - 1)) : (a >= 20 ? 19 + gap + (a - 20) : a);
                sc.add(kd, xa, -(gap + k));
            }
            for (int b = 0; b < 25; ++b) {
                sc.add(kd, -(gap + k), b);
                sc.add(kd, 19 + gap + k, b);
            }
        }
        sc.sort();
    };
    auto bottom_density = [&](Real gap) {
        Scene sc;
        build(sc, gap);
        Solve s;
        SolveControl c;
        c.max_iter = 1;
        s.run(sc, c);
        for (Index i = 0; i < sc.n(); ++i)
            if (sc.fluid(i) && sc.site_x(i) == 9 && sc.site_y(i) == 0)
                return s.rho[static_cast<std::size_t>(i)] / kRho0;
        return 0.0;
    };
    Real lo = 1.0, hi = 1.2;
    for (int it = 0; it < 40; ++it) {
        const Real mid = 0.5 * (lo + hi);
        (bottom_density(mid) > 1 ? lo : hi) = mid;
    }
    const Real gap = 0.5 * (lo + hi);
    std::printf("  equilibrium gap %.5f l0\n", gap);
    EXPECT_NEAR(gap, 1.0528, 0.0005);
    Scene sc;
    build(sc, gap);
    Solve s;
    SolveControl ctl;
    ctl.eta = 1e-10;
    ctl.max_iter = 5000;
    s.run(sc, ctl);
    EXPECT_TRUE(s.st.converged);
    std::printf("  eta = 1e-10: %d iterations\n", s.st.iterations);
    std::map<int, Real> centre;
    for (Index i = 0; i < sc.n(); ++i)
        if (sc.fluid(i) && sc.site_x(i) == 9)
            centre[sc.site_y(i)] = s.p[static_cast<std::size_t>(i)];
    const Real hyd = kRho0 * kG * 19.5 * kL0;
    std::printf("  p bottom %.1f Pa = %.3f rho0 g H\n", centre[0], centre[0] / hyd);
    EXPECT_GT(centre[0], 0.3 * hyd);
    EXPECT_LT(centre[0], 1.5 * hyd);
    for (int row = 0; row + 2 < 19; row += 2)
        EXPECT_GT(centre[row], centre[row + 2]) << "row " << row;
    report_balance(sc, s);
}

// ---------------------------------------------------------------------------------------------
// 5. Thread independence
// ---------------------------------------------------------------------------------------------

TEST(IisphThreading, SolveIsBitwiseIdenticalOnOneAndTwoThreads) {
    // Jittered fluid over and beside a wall, so that every particle has a different pressure.
    Scene sc;
    sc.tank(24, 16, 3, 18, true);
    sc.jitter(0.15, 4);
    sc.sort();
    SolveControl ctl;
    ctl.eta = 1e-4;
    ctl.max_iter = 40;
    const int nt = omp_get_max_threads();
    omp_set_num_threads(1);
    Solve a;
    a.run(sc, ctl);
    omp_set_num_threads(2);
    Solve b;
    b.run(sc, ctl);
    omp_set_num_threads(nt);
    EXPECT_EQ(a.st.iterations, b.st.iterations);
    EXPECT_EQ(a.st.avg_density_error, b.st.avg_density_error);
    Real pmax = 0;
    for (std::size_t i = 0; i < sc.un(); ++i) {
        pmax = std::max(pmax, a.p[i]);
        ASSERT_EQ(a.vb[i], b.vb[i]) << i;
        ASSERT_EQ(a.rho[i], b.rho[i]) << i;
        ASSERT_EQ(a.dx[i], b.dx[i]) << i;
        ASSERT_EQ(a.radv[i], b.radv[i]) << i;
        ASSERT_EQ(a.aii[i], b.aii[i]) << i;
        ASSERT_EQ(a.err[i], b.err[i]) << i;
        ASSERT_EQ(a.p[i], b.p[i]) << i;
        ASSERT_EQ(a.ax[i], b.ax[i]) << i;
        ASSERT_EQ(a.ay[i], b.ay[i]) << i;
    }
    EXPECT_GT(pmax, 0.0);
}

}  // namespace wcmps::kernels::iisph
