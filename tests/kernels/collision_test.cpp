// SPDX-License-Identifier: MIT
#include "kernels/collision.hpp"

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"
#include "kernels/kinds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace wcmps::kernels {

namespace {
struct Pair {
    ParticleStore s;
    CellGrid grid{-1, -1, 1, 1, 0.05, CellOrder::Morton};
    CellList cl;
    void sort() { cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y)); }
    /// Two fluid particles 4 mm apart approaching at 1 m/s each, sorted.
    void head_on() {
        s.append(Kind::Fluid, 0.0, 0.0, -1);
        s.append(Kind::Fluid, 0.004, 0.0, -1);
        s.data(RealField::U)[0] = 1.0;
        s.data(RealField::U)[1] = -1.0;
        sort();
    }
    long long run(Real dist, Real e, std::vector<Real>& du, std::vector<Real>& dv) {
        du.assign(static_cast<std::size_t>(s.size()), 0);
        dv.assign(du.size(), 0);
        kinds_as_real(s.size(), s.data(IntField::Kind), s.data(RealField::KindR));
        return collision(s.size(), s.data(RealField::X), s.data(RealField::Y), s.data(RealField::U),
                         s.data(RealField::V), s.data(RealField::KindR), s.data(RealField::WallNx),
                         s.data(RealField::WallNy), cl.view(), dist, e, du.data(), dv.data());
    }
};
}  // namespace

TEST(Collision, HeadOnPairReversesApproachWithRestitution) {
    Pair p;
    p.head_on();
    std::vector<Real> du, dv;
    EXPECT_EQ(p.run(0.005, 0.2, du, dv), 2);
    const Real* u = p.s.data(RealField::U);
    const Real* x = p.s.data(RealField::X);
    const Index a = x[0] < x[1] ? 0 : 1, b = 1 - a;
    const Real ua = u[a] + du[static_cast<std::size_t>(a)],
               ub = u[b] + du[static_cast<std::size_t>(b)];
    EXPECT_NEAR(ua + ub, 0.0, 1e-14);        // momentum conserved
    EXPECT_NEAR(ub - ua, 0.2 * 2.0, 1e-14);  // separating at e times the approach speed
    EXPECT_NEAR(dv[0], 0.0, 1e-15);
}

TEST(Collision, AnEmptyTargetListComputesNothing) {
    // The head-on pair of the test above, with an empty target list (null data, as an empty
    // vector gives): no pair is counted and du, dv are not written. With every particle as
    // target (the default), the same call counts both.
    Pair p;
    p.head_on();
    std::vector<Real> du(2, 7.0), dv(2, 7.0);
    const std::vector<Index> none;
    kinds_as_real(p.s.size(), p.s.data(IntField::Kind), p.s.data(RealField::KindR));
    EXPECT_EQ(collision(p.s.size(), p.s.data(RealField::X), p.s.data(RealField::Y),
                        p.s.data(RealField::U), p.s.data(RealField::V), p.s.data(RealField::KindR),
                        p.s.data(RealField::WallNx), p.s.data(RealField::WallNy), p.cl.view(),
                        0.005, 0.2, du.data(), dv.data(), none.data(), 0),
              0);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(du[i], 7.0);
        EXPECT_EQ(dv[i], 7.0);
    }
    EXPECT_EQ(p.run(0.005, 0.2, du, dv), 2);
}

TEST(Collision, SeparatingOrDistantPairsAreUntouched) {
    Pair p;
    p.s.append(Kind::Fluid, 0.0, 0.0, -1);
    p.s.append(Kind::Fluid, 0.004, 0.0, -1);
    p.s.append(Kind::Fluid, 0.5, 0.5, -1);
    p.s.append(Kind::Fluid, 0.51, 0.5, -1);  // approaching, but farther than the distance
    p.s.data(RealField::U)[0] = -1.0;        // 0 and 1 separate
    p.s.data(RealField::U)[1] = 1.0;
    p.s.data(RealField::U)[2] = 1.0;
    p.sort();
    std::vector<Real> du, dv;
    EXPECT_EQ(p.run(0.005, 0.2, du, dv), 0);
    for (const Real d : du)
        EXPECT_EQ(d, 0.0);
}

TEST(Collision, FixedWallTakesTheWholeImpulse) {
    Pair p;
    p.s.append(Kind::Fluid, 0.0, 0.004, -1);
    p.s.append(Kind::Wall, 0.0, 0.0, 0);
    p.s.data(RealField::WallNy)[1] = -1.0;  // floor
    p.s.data(RealField::V)[0] = -2.0;
    p.sort();
    std::vector<Real> du, dv;
    p.run(0.005, 0.5, du, dv);
    const Index f = p.s.data(IntField::Kind)[0] == kFluid ? 0 : 1;
    EXPECT_NEAR(p.s.data(RealField::V)[f] + dv[static_cast<std::size_t>(f)], 1.0, 1e-14);  // -e v
    EXPECT_EQ(dv[static_cast<std::size_t>(1 - f)], 0.0);  // the wall does not move
}

TEST(Collision, ParticleSlidingIntoTheGapBetweenWallParticlesIsReflected) {
    // Wall layer along x = 0.005 (spacing 0.01, normal +x); a fluid particle exactly between two
    // wall particles, 0.3 l0 from their line, moving into the wall parallel to the pair axes.
    Pair p;
    for (int j = 0; j < 5; ++j) {
        const Index w = p.s.append(Kind::Wall, 0.005, 0.01 * j, 0);
        p.s.data(RealField::WallNx)[w] = 1.0;
    }
    const Index f = p.s.append(Kind::Fluid, 0.002, 0.025, -1);
    p.s.data(RealField::U)[f] = 0.5;
    p.sort();
    std::vector<Real> du, dv;
    p.run(0.005, 0.2, du, dv);
    for (Index i = 0; i < p.s.size(); ++i) {
        if (p.s.data(IntField::Kind)[i] != kFluid) continue;
        EXPECT_NEAR(p.s.data(RealField::U)[i] + du[static_cast<std::size_t>(i)], -0.1, 1e-12);
        EXPECT_NEAR(dv[static_cast<std::size_t>(i)], 0.0, 1e-12);
    }
    // Moving away from the wall: untouched.
    for (Index i = 0; i < p.s.size(); ++i)
        if (p.s.data(IntField::Kind)[i] == kFluid) p.s.data(RealField::U)[i] = -0.5;
    p.run(0.005, 0.2, du, dv);
    for (const Real d : du)
        EXPECT_EQ(d, 0.0);
}

TEST(Collision, ConservesMomentumOfARandomCloud) {
    Pair p;
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> pos(-0.05, 0.05), vel(-1, 1);
    for (int i = 0; i < 400; ++i) {
        p.s.append(Kind::Fluid, pos(rng), pos(rng), -1);
        p.s.data(RealField::U)[i] = vel(rng);
        p.s.data(RealField::V)[i] = vel(rng);
    }
    p.sort();
    std::vector<Real> du, dv;
    EXPECT_GT(p.run(0.004, 0.2, du, dv), 0);
    Real sx = 0, sy = 0;
    for (std::size_t i = 0; i < du.size(); ++i) {
        sx += du[i];
        sy += dv[i];
    }
    EXPECT_NEAR(sx, 0.0, 1e-12);
    EXPECT_NEAR(sy, 0.0, 1e-12);
}

TEST(Collision, CulledPassOverEveryParticleEqualsThePlainPassBitForBit) {
    // Every particle as target takes the culled block loop (count * 64 >= n); a list of one
    // target takes the plain one. The two must agree to the last bit for every particle, walls
    // included (a floor of wall-layer particles under a random cloud, approaching it).
    Pair p;
    std::mt19937 rng(5);
    std::uniform_real_distribution<Real> px(-0.2, 0.2), py(0.0, 0.1), vel(-1, 1);
    for (int i = 0; i < 80; ++i) {
        const Index k = p.s.append(Kind::Wall, -0.2 + 0.005 * i, -0.0025, 0);
        p.s.data(RealField::WallNy)[k] = 1;
    }
    for (int i = 0; i < 1500; ++i) {
        const Index k = p.s.append(Kind::Fluid, px(rng), py(rng), -1);
        p.s.data(RealField::U)[k] = vel(rng);
        p.s.data(RealField::V)[k] = vel(rng) - 0.5;
    }
    p.sort();
    std::vector<Real> du, dv;
    const long long all = p.run(0.004, 0.2, du, dv);
    EXPECT_GT(all, 100);
    long long sum = 0;
    std::vector<Real> da(du.size(), 7), db(du.size(), 7);
    for (Index i = 0; i < p.s.size(); ++i) {
        sum += collision(p.s.size(), p.s.data(RealField::X), p.s.data(RealField::Y),
                         p.s.data(RealField::U), p.s.data(RealField::V), p.s.data(RealField::KindR),
                         p.s.data(RealField::WallNx), p.s.data(RealField::WallNy), p.cl.view(),
                         0.004, 0.2, da.data(), db.data(), &i, 1);
        const auto k = static_cast<std::size_t>(i);
        ASSERT_EQ(std::memcmp(&da[k], &du[k], sizeof(Real)), 0) << i;
        ASSERT_EQ(std::memcmp(&db[k], &dv[k], sizeof(Real)), 0) << i;
    }
    EXPECT_EQ(sum, all);
}

namespace {
// DPC on a pair, l0 = 0.01 m, re = 3.1 l0, reach 0.85 l0, lambda 0.2, dt 1e-4 s.
DpcParams dpc_params(Real p_max) {
    return {0.01, 0.0085, 0.031, 0.2, 0.0, p_max, 1e-4, 1000.0};
}
long long run_dpc(Pair& p, Real p_max, std::vector<Real>& du, std::vector<Real>& dv) {
    du.assign(static_cast<std::size_t>(p.s.size()), 0);
    dv.assign(du.size(), 0);
    std::vector<Real> kind_real(du.size());
    kinds_as_real(p.s.size(), p.s.data(IntField::Kind), kind_real.data());
    return dpc(p.s.size(), p.s.data(RealField::X), p.s.data(RealField::Y), p.s.data(RealField::U),
               p.s.data(RealField::V), p.s.data(RealField::P), kind_real.data(), p.cl.view(),
               dpc_params(p_max), du.data(), dv.data());
}
}  // namespace

TEST(Dpc, ApproachingFluidPairMeetsAtTheirMeanVelocityBelowHalfSpacing) {
    // r = 0.004 m < l0/2: k = 1, f_m = 1/2, so du_i = -(u_ij.r_ij)/(r^2 + eta^2) r_ij / 2 and the
    // approaching normal velocity is removed up to the eta^2 = 0.01 l0^2 regularisation.
    Pair p;
    p.s.append(Kind::Fluid, 0.0, 0.0, -1);
    p.s.append(Kind::Fluid, 0.004, 0.0, -1);
    p.s.data(RealField::U)[0] = 1.0;  // the left one moves right, the right one left
    p.s.data(RealField::U)[1] = -1.0;
    p.sort();
    const Real* x = p.s.data(RealField::X);
    const Real* u = p.s.data(RealField::U);
    std::vector<Real> du, dv;
    EXPECT_EQ(run_dpc(p, 0.0, du, dv), 2);
    const Index a = x[0] < x[1] ? 0 : 1, b = 1 - a;
    const Real ua = u[a] + du[static_cast<std::size_t>(a)];
    const Real ub = u[b] + du[static_cast<std::size_t>(b)];
    EXPECT_NEAR(ua + ub, 0.0, 1e-14);  // momentum conserved
    const Real r2 = 0.004 * 0.004, eta2 = 1e-6;
    // Still approaching (ub - ua < 0), at 2 eta^2/(r^2 + eta^2) m/s instead of 2 m/s.
    EXPECT_NEAR(ub - ua, -2.0 * eta2 / (r2 + eta2), 1e-12);
    EXPECT_NEAR(dv[0], 0.0, 1e-15);
}

TEST(Dpc, SeparatingPairFeelsTheBackgroundPressureRepulsion) {
    // Not approaching: du_i = (dt/rho0) chi clamp(lambda |p_i + p_j|, p_min, lambda p_max)
    // r_ij/(r^2 + eta^2), with chi = sqrt(w(r)/w(l0/2)) for r = 0.007 m.
    Pair p;
    p.s.append(Kind::Fluid, 0.0, 0.0, -1);
    p.s.append(Kind::Fluid, 0.007, 0.0, -1);
    p.s.data(RealField::P)[0] = 3000.0;
    p.s.data(RealField::P)[1] = 1000.0;
    p.sort();
    const Real* x = p.s.data(RealField::X);
    std::vector<Real> du, dv;
    EXPECT_EQ(run_dpc(p, 1.0e4, du, dv), 0);
    const Index a = x[0] < x[1] ? 0 : 1, b = 1 - a;
    const Real w = std::pow(1 - 0.007 / 0.031, 3), wh = std::pow(1 - 0.005 / 0.031, 3);
    const Real pb = std::sqrt(w / wh) * 0.2 * 4000.0;
    const Real expect = 1e-4 / 1000.0 * pb * 0.007 / (0.007 * 0.007 + 1e-6);
    EXPECT_NEAR(du[static_cast<std::size_t>(a)], -expect, 1e-15);  // a is on the left: pushed left
    EXPECT_NEAR(du[static_cast<std::size_t>(b)], expect, 1e-15);
    // The background pressure is capped at lambda p_max.
    EXPECT_EQ(run_dpc(p, 1000.0, du, dv), 0);
    EXPECT_NEAR(du[static_cast<std::size_t>(b)], expect * 1000.0 / 4000.0, 1e-15);
}

TEST(Dpc, LatticeAtItsSpacingIsUntouched) {
    // Neighbours at l0 are beyond the 0.85 l0 reach: a compressed-but-ordered lattice keeps
    // its pressure support to the pressure gradient alone.
    Pair p;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            p.s.append(Kind::Fluid, 0.0099 * i, 0.0099 * j, -1);
    Real* pr = p.s.data(RealField::P);
    for (Index i = 0; i < p.s.size(); ++i)
        pr[i] = 5000.0;
    p.sort();
    std::vector<Real> du, dv;
    EXPECT_EQ(run_dpc(p, 5000.0, du, dv), 0);
    for (std::size_t i = 0; i < du.size(); ++i) {
        EXPECT_EQ(du[i], 0.0);
        EXPECT_EQ(dv[i], 0.0);
    }
}

}  // namespace wcmps::kernels
