// SPDX-License-Identifier: MIT
#include "kernels/collision.hpp"

#include "engine/particle_store.hpp"

#include <gtest/gtest.h>

#include <random>

namespace wcmps::kernels {

namespace {
struct Pair {
    ParticleStore s;
    CellGrid grid{-1, -1, 1, 1, 0.05, CellOrder::Morton};
    CellList cl;
    void sort() { cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y)); }
    long long run(Real dist, Real e, std::vector<Real>& du, std::vector<Real>& dv) {
        du.assign(static_cast<std::size_t>(s.size()), 0);
        dv.assign(du.size(), 0);
        return collision(s.size(), s.data(RealField::X), s.data(RealField::Y), s.data(RealField::U),
                         s.data(RealField::V), s.data(IntField::Kind), s.data(RealField::WallNx),
                         s.data(RealField::WallNy), cl.view(), dist, e, du.data(), dv.data());
    }
};
}  // namespace

TEST(Collision, HeadOnPairReversesApproachWithRestitution) {
    Pair p;
    p.s.append(Kind::Fluid, 0.0, 0.0, -1);
    p.s.append(Kind::Fluid, 0.004, 0.0, -1);
    p.s.data(RealField::U)[0] = 1.0;
    p.s.data(RealField::U)[1] = -1.0;
    p.sort();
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

}  // namespace wcmps::kernels
