// SPDX-License-Identifier: MIT
// The particle-wise updates of kernels/integrate.hpp against their closed forms: free fall and a
// viscous decay in the predictor, the corrector's theta and displacements, the collision
// updates, the shift's cap and surface projection, the continuity update's branches and the
// corrective matrix on the lattice (M = I/d: nothing changes) and on a sheared M.
#include "kernels/integrate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace wcmps::kernels {

namespace {

/// Four particles: two fluid, a wall particle of the tank and one of the gate (Body 1).
struct Quad {
    std::vector<Real> x{0.1, 0.2, 0.3, 0.4}, y{0.5, 0.6, 0.0, 0.1};
    std::vector<Real> u{1.0, -2.0, 0.7, 0.3}, v{0.5, 0.0, 0.2, 0.4};
    std::vector<std::int32_t> kind{kFluid, kFluid, kWall, kWall}, body{0, 0, 0, 1};
    std::vector<Real> nut{1e-4, 0, 0, 0}, lapu{10, 20, 0, 0}, lapv{-5, 0, 0, 0};
    std::vector<Real> dudx{0.1, 0.2, 0, 0}, dvdy{0.3, -0.2, 0, 0};
    std::vector<Real> axs{0.01, 0, 0, 0}, ays{0, 0.02, 0, 0};
    std::vector<Real> axp{2.0, 4.0, 0, 0}, ayp{-1.0, 3.0, 0, 0};
    std::vector<Real> avx{1, 1, 0, 0}, avy{2, 2, 0, 0};
    std::vector<Real> xs = zeros(), ys = zeros(), us = zeros(), vs = zeros(), div = zeros();
    static std::vector<Real> zeros() { return std::vector<Real>(4, 0.0); }
    PredictorFields fields() {
        return {x.data(),   y.data(),    u.data(),    v.data(),    kind.data(), body.data(),
                nut.data(), lapu.data(), lapv.data(), dudx.data(), dvdy.data(), axs.data(),
                ays.data(), axp.data(),  ayp.data(),  avx.data(),  avy.data(),  xs.data(),
                ys.data(),  us.data(),   vs.data(),   div.data()};
    }
};

}  // namespace

TEST(Integrate, PredictorIsTheExplicitEulerOfEveryTerm) {
    Quad q;
    PredictorParams p;
    p.nu = 1e-6;
    p.g = 9.81;
    p.theta = 0.75;
    p.dt = 1e-3;
    p.gate_v = 0.2;
    p.av = true;
    p.av_coef = 0.5;
    const Real disp2 = predict(4, q.fields(), p);
    // Fluid 0: u* = u + dt [(nu + nu_t) lap u + a_sps + (1 - theta) a_p + av_coef av].
    const Real nue = 1e-6 + 1e-4;
    const Real us0 = 1.0 + 1e-3 * (nue * 10 + 0.01 + 0.25 * 2.0 + 0.5 * 1);
    const Real vs0 = 0.5 + 1e-3 * (-9.81 + nue * -5 + 0 + 0.25 * -1.0 + 0.5 * 2);
    EXPECT_DOUBLE_EQ(q.us[0], us0);
    EXPECT_DOUBLE_EQ(q.vs[0], vs0);
    EXPECT_DOUBLE_EQ(q.xs[0], 0.1 + 1e-3 * us0);
    EXPECT_DOUBLE_EQ(q.ys[0], 0.5 + 1e-3 * vs0);
    EXPECT_DOUBLE_EQ(q.div[0], 0.4);
    // The tank's wall stays; the gate rises at its speed; both carry their prescribed velocity.
    EXPECT_EQ(q.xs[2], 0.3);
    EXPECT_EQ(q.ys[2], 0.0);
    EXPECT_EQ(q.u[2], 0.0);
    EXPECT_EQ(q.v[2], 0.0);
    EXPECT_DOUBLE_EQ(q.ys[3], 0.1 + 1e-3 * 0.2);
    EXPECT_EQ(q.v[3], 0.2);
    EXPECT_EQ(q.vs[3], 0.2);
    // The largest fluid displacement (particle 1: |u*| ~ 2 m/s).
    const Real d1 = (q.xs[1] - 0.2) * (q.xs[1] - 0.2) + (q.ys[1] - 0.6) * (q.ys[1] - 0.6);
    EXPECT_DOUBLE_EQ(disp2, d1);
}

TEST(Integrate, FreeFallWithoutOtherTermsGainsGDt) {
    Quad q;
    for (auto* f : {&q.nut, &q.lapu, &q.lapv, &q.axs, &q.ays, &q.axp, &q.ayp})
        *f = Quad::zeros();
    PredictorParams p;
    p.g = 9.81;
    p.dt = 2e-4;
    predict(4, q.fields(), p);
    EXPECT_DOUBLE_EQ(q.vs[0], 0.5 - 9.81 * 2e-4);
    EXPECT_DOUBLE_EQ(q.us[1], -2.0);
}

TEST(Integrate, CorrectorStoresTheAccelerationAndMovesByTheNewVelocity) {
    Quad q;
    q.xs = {0.11, 0.19, 0.3, 0.4};
    q.ys = {0.5, 0.61, 0.0, 0.2};
    q.us = {1.0, -1.0, 0.0, 0.0};
    q.vs = {0.0, 1.0, 0.0, 0.2};
    std::vector<Real> ax{1000.0, -2000.0, 5.0, 5.0}, ay{0.0, 500.0, 5.0, 5.0};  // grad p [Pa/m]
    Real shift2 = -1;
    const Real d2 = correct(4, q.x.data(), q.y.data(), q.u.data(), q.v.data(), q.kind.data(),
                            q.xs.data(), q.ys.data(), q.us.data(), q.vs.data(), ax.data(),
                            ay.data(), 1000.0, 0.5, 1e-3, shift2);
    // a_p = -grad p / rho0; u = u* + theta dt a_p; r = r^n + dt u.
    EXPECT_DOUBLE_EQ(ax[0], -1.0);
    EXPECT_DOUBLE_EQ(q.u[0], 1.0 + 0.5 * 1e-3 * -1.0);
    EXPECT_DOUBLE_EQ(q.x[0], 0.1 + 1e-3 * q.u[0]);
    EXPECT_DOUBLE_EQ(q.v[1], 1.0 + 0.5 * 1e-3 * -0.5);
    // Walls: no acceleration, moved to r*.
    EXPECT_EQ(ax[2], 0.0);
    EXPECT_EQ(q.y[3], 0.2);
    // |r^{n+1} - r^n|^2 as the kernel forms it (r^{n+1} - r^n, not dt u: they differ in the last
    // bit).
    const Real dx0 = q.x[0] - 0.1, dy0 = q.y[0] - 0.5, dx1 = q.x[1] - 0.2, dy1 = q.y[1] - 0.6;
    EXPECT_DOUBLE_EQ(d2, std::max(dx0 * dx0 + dy0 * dy0, dx1 * dx1 + dy1 * dy1));
    const Real sx0 = q.x[0] - 0.11, sy0 = q.y[0] - 0.5, sx1 = q.x[1] - 0.19, sy1 = q.y[1] - 0.61;
    EXPECT_DOUBLE_EQ(shift2, std::max(sx0 * sx0 + sy0 * sy0, sx1 * sx1 + sy1 * sy1));
}

TEST(Integrate, VelocityChangesMoveOnlyTheirParticles) {
    Quad q;
    std::vector<Real> du{0.1, 0.2, 0.3, 0.4}, dv{-0.1, -0.2, -0.3, -0.4};
    const Index tg[] = {1};
    apply_velocity_change(1, tg, q.x.data(), q.y.data(), q.u.data(), q.v.data(), du.data(),
                          dv.data(), 0.01);
    EXPECT_DOUBLE_EQ(q.u[1], -1.8);
    EXPECT_DOUBLE_EQ(q.y[1], 0.6 - 0.002);
    EXPECT_EQ(q.u[0], 1.0);
    Quad r;
    apply_velocity_change_fluid(4, r.kind.data(), r.x.data(), r.y.data(), r.u.data(), r.v.data(),
                                du.data(), dv.data(), 0.01);
    EXPECT_DOUBLE_EQ(r.u[0], 1.1);
    EXPECT_DOUBLE_EQ(r.u[1], -1.8);
    EXPECT_EQ(r.u[2], 0.7);  // a wall is not moved
}

TEST(Integrate, ShiftIsCappedAndAlongTheSurfaceNearIt) {
    // Particle 0 inside (n = n0), particle 1 near the surface (n < 0.98 n0) with grad n along y.
    std::vector<Real> x{0, 1}, y{0, 1}, u{2.0, 2.0}, v{0, 0}, nc{10, 10};
    std::vector<Real> gnx{1e4, 3.0}, gny{0.0, 4.0}, n{20, 19}, zero{0, 0};
    std::vector<std::int32_t> kind{kFluid, kFluid};
    const ShiftFields f{x.data(),   y.data(), u.data(),    v.data(),    nc.data(),   gnx.data(),
                        gny.data(), n.data(), zero.data(), zero.data(), zero.data(), kind.data()};
    const Real l0 = 0.01, n0 = 20, dt = 1e-3;
    shift(2, f, 2.0, l0, n0, dt);
    // Particle 0: -A l0 |u| dt grad n / n0 = -2 * 0.01 * 2 * 1e-3 * 1e4 / 20 = -0.02 m, capped at
    // 0.05 l0 = 5e-4 m, and nc carried by grad n . dr.
    EXPECT_DOUBLE_EQ(x[0], -5e-4);
    EXPECT_DOUBLE_EQ(nc[0], 10 + 1e4 * -5e-4);
    // Particle 1: the component along grad n = (3, 4) is removed: what is left is normal to it.
    const Real sx = x[1] - 1, sy = y[1] - 1;
    EXPECT_NEAR(sx * 3 + sy * 4, 0.0, 1e-18);
    EXPECT_EQ(sx, 0.0);  // dr was along grad n entirely
}

TEST(Integrate, ContinuityUpdateTakesEachBranch) {
    // fluid inside, fluid at the surface, wall layer, dummy
    std::vector<std::int32_t> kind{kFluid, kFluid, kWall, kDummy};
    std::vector<Real> nc{20.0, 19.0, 21.0, 5.0}, rate{100.0, 100.0, 50.0, 1.0};
    std::vector<Real> diff{1.0, 1.0, 2.0, 1.0}, nsum{20.5, 18.0, 0, 0}, next(4, -1.0);
    continuity_update(4, kind.data(), nc.data(), rate.data(), diff.data(), nsum.data(), 10.0, 3.0,
                      19.4, 20.0, true, 1e-3, next.data());
    EXPECT_DOUBLE_EQ(next[0], 20.0 + 1e-3 * (100.0 + 10.0 * 1.0));
    EXPECT_EQ(next[1], 20.0);  // the free surface is reset to n0
    EXPECT_DOUBLE_EQ(next[2], 21.0 + 1e-3 * (50.0 + 3.0 * 2.0));
    EXPECT_EQ(next[3], 0.0);
    continuity_update(4, kind.data(), nc.data(), rate.data(), diff.data(), nsum.data(), 10.0, 3.0,
                      19.4, 20.0, false, 1e-3, next.data());
    EXPECT_EQ(next[2], 0.0);  // without the walls' continuity PND
}

TEST(Integrate, CorrectiveMatrixIsTheIdentityOnTheLatticeAndInvertsAShearedM) {
    std::vector<std::int32_t> kind{kFluid, kFluid, kFluid, kWall}, surf{0, 0, 1, 0};
    // M = I/d on the lattice (d = 2); particle 1: M = [[0.6, 0.1], [0.1, 0.4]].
    std::vector<Real> mxx{0.5, 0.6, 0.5, 0.5}, mxy{0.0, 0.1, 0.0, 0.0}, myy{0.5, 0.4, 0.5, 0.5};
    std::vector<Real> ax{3.0, 1.0, 7.0, 9.0}, ay{-2.0, 2.0, 7.0, 9.0};
    apply_corrective_matrix(4, kind.data(), surf.data(), mxx.data(), mxy.data(), myy.data(),
                            0.9 / 4, ax.data(), ay.data());
    EXPECT_DOUBLE_EQ(ax[0], 3.0);
    EXPECT_DOUBLE_EQ(ay[0], -2.0);
    // (1/d) M^-1 (1, 2): det = 0.23; M^-1 = [[0.4, -0.1], [-0.1, 0.6]] / 0.23.
    EXPECT_NEAR(ax[1], (0.4 * 1 - 0.1 * 2) / (0.23 * 2), 1e-15);
    EXPECT_NEAR(ay[1], (0.6 * 2 - 0.1 * 1) / (0.23 * 2), 1e-15);
    EXPECT_EQ(ax[2], 7.0);  // surface particles are left alone
    EXPECT_EQ(ax[3], 9.0);  // walls too
    // det M below the bound: left alone.
    std::vector<Real> bx{1.0}, by{1.0}, sxx{0.2}, sxy{0.0}, syy{0.2};
    std::vector<std::int32_t> k1{kFluid}, s1{0};
    apply_corrective_matrix(1, k1.data(), s1.data(), sxx.data(), sxy.data(), syy.data(), 0.9 / 4,
                            bx.data(), by.data());
    EXPECT_EQ(bx[0], 1.0);
}

TEST(Integrate, ReductionsAndFlags) {
    std::vector<Real> a{-1.0, 3.0, 2.0, 5.0};
    std::vector<std::int32_t> kind{kFluid, kFluid, kFluid, kWall};
    EXPECT_EQ(max_value(4, a.data()), 5.0);
    EXPECT_EQ(max_fluid_value(4, kind.data(), a.data()), 3.0);
    std::vector<Real> nd{10, 20, 5, 5};
    std::vector<std::int32_t> k2{kFluid, kFluid, kWall, kDummy}, surf(4, -1);
    free_surface_flags(4, k2.data(), nd.data(), 19.4, surf.data());
    EXPECT_EQ(surf, (std::vector<std::int32_t>{1, 0, 1, 0}));
    std::vector<std::int32_t> id{3, 0, 2};
    std::vector<Index> inv(4, -1);
    invert_ids(3, id.data(), inv.data());
    EXPECT_EQ(inv, (std::vector<Index>{1, -1, 2, 0}));
}

}  // namespace wcmps::kernels
