// SPDX-License-Identifier: MIT
#include "engine/scene/scene.hpp"

#include "engine/case/loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace wcmps {

namespace {
CaseConfig small_case(std::vector<std::string> sets = {}) {
    const std::string text = R"(
[case]
name = "s"
[tank]
length = 0.5
height = 0.3
[water.a]
x_min = 0.0
x_max = 0.2
y_max = 0.1
[particles]
spacing = 0.01
hydrostatic = false
[time]
end = 10.0
)";
    return load_case_text(text, "scene.toml", ".", sets);
}
std::size_t count(const ParticleStore& s, Kind k) {
    std::size_t c = 0;
    for (Index i = 0; i < s.size(); ++i)
        c += s.data(IntField::Kind)[i] == static_cast<std::int32_t>(k);
    return c;
}
}  // namespace

TEST(Scene, DerivedWallLayersCoverTheSupport) {
    EXPECT_EQ(derived_wall_layers(0.04, 0.01, 0), 4);   // re = 4 l0: 1 wall + 3 dummy
    EXPECT_EQ(derived_wall_layers(0.031, 0.01, 0), 4);  // at least 4
    EXPECT_EQ(derived_wall_layers(0.05, 0.01, 0), 5);
    EXPECT_EQ(derived_wall_layers(0.04, 0.01, 6), 6);  // requested
}

TEST(Scene, CountsOfFluidWallAndDummyParticles) {
    ParticleStore s;
    const CaseConfig c = small_case();
    const SceneInfo info = build_scene(c, 0.04, 1e5, 1.0, s);
    EXPECT_EQ(info.n_fluid, 20 * 10);
    EXPECT_DOUBLE_EQ(info.fluid_area, 0.2 * 0.1);  // volume conserved on the lattice
    // Bottom: (50 + 2 x 4) columns x 4 rows; sides: 30 rows x 4 layers x 2.
    EXPECT_EQ(info.n_wall + info.n_dummy, 58 * 4 + 2 * 30 * 4);
    // Wall layer: bottom row 52 (incl. corners) + 2 x 30 side particles.
    EXPECT_EQ(info.n_wall, 52 + 60);
    EXPECT_EQ(count(s, Kind::Wall), static_cast<std::size_t>(info.n_wall));
    EXPECT_FALSE(info.truncated);
}

TEST(Scene, WallLayerIsAClosedRingAtTheCorners) {
    // method.md §9: a dummy at the corner position of the wall layer leaks.
    ParticleStore s;
    build_scene(small_case(), 0.04, 1e5, 1.0, s);
    bool left = false, right = false;
    for (Index i = 0; i < s.size(); ++i) {
        const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
        const auto k = s.data(IntField::Kind)[i];
        if (std::abs(x + 0.005) < 1e-9 && std::abs(y + 0.005) < 1e-9) left = (k == kWall);
        if (std::abs(x - 0.505) < 1e-9 && std::abs(y + 0.005) < 1e-9) right = (k == kWall);
        // No wall or dummy inside the fluid domain.
        if (k != kFluid) {
            EXPECT_TRUE(x < 0 || x > 0.5 || y < 0) << x << " " << y;
        }
    }
    EXPECT_TRUE(left);
    EXPECT_TRUE(right);
}

TEST(Scene, EveryDummyHasTheNearestWallParticleAsParent) {
    ParticleStore s;
    build_scene(small_case(), 0.04, 1e5, 1.0, s);
    std::map<std::int32_t, Index> by_id;
    for (Index i = 0; i < s.size(); ++i)
        by_id[s.data(IntField::Id)[i]] = i;
    for (Index i = 0; i < s.size(); ++i) {
        if (s.data(IntField::Kind)[i] != kDummy) {
            EXPECT_EQ(s.data(IntField::Parent)[i], -1);
            continue;
        }
        const Index j = by_id.at(s.data(IntField::Parent)[i]);
        EXPECT_EQ(s.data(IntField::Kind)[j], kWall);
        const Real d = std::hypot(s.data(RealField::X)[i] - s.data(RealField::X)[j],
                                  s.data(RealField::Y)[i] - s.data(RealField::Y)[j]);
        EXPECT_LE(d, 3 * std::sqrt(2.0) * 0.01 + 1e-9);  // at most 3 layers, diagonally at corners
    }
}

TEST(Scene, ChannelBeyondTheReachOfTheFrontIsTruncated) {
    ParticleStore s;
    CaseConfig c = small_case({"tank.length=20.0", "time.end=0.5"});
    const SceneInfo info = build_scene(c, 0.04, 1e5, 1.0, s);
    EXPECT_TRUE(info.truncated);
    // x_face + 1.2 * 2 sqrt(g H) t + 2 re, rounded up to the lattice.
    const Real reach = 0.2 + 1.2 * 2 * std::sqrt(9.81 * 0.1) * 0.5 + 0.08;
    EXPECT_NEAR(info.length, std::ceil(reach / 0.01) * 0.01, 1e-12);
    EXPECT_NE(info.truncation_note.find("truncated"), std::string::npos);
    c.tank.truncate = false;
    EXPECT_FALSE(build_scene(c, 0.04, 1e5, 1.0, s).truncated);
}

TEST(Scene, HydrostaticRowHeightCompressesByTheEquationOfState) {
    // For a = 0 nothing moves; for a > 0 the spacing at depth d is (1 + a d)^(-1/gamma).
    EXPECT_DOUBLE_EQ(hydrostatic_row_height(0.3, 0.6, 0.0, 7.0), 0.3);
    const Real a = 1000 * 9.81 / 1.75e5, D = 0.6, g = 7;
    const Real e = 1e-6, eta = 0.2;
    const Real slope =
        (hydrostatic_row_height(eta + e, D, a, g) - hydrostatic_row_height(eta - e, D, a, g)) /
        (2 * e);
    EXPECT_NEAR(slope, std::pow(1 + a * (D - eta), -1 / g), 1e-8);
    EXPECT_LT(hydrostatic_row_height(D, D, a, g), D);  // the column shrinks
}

TEST(Scene, GateIsAPlateWithAWallLayerAllRoundAndMovesAsBody1) {
    ParticleStore s;
    // A downstream layer of 4 l0, the thinnest block the loader takes (issue 22).
    const CaseConfig c =
        small_case({"gate.x=0.2", "gate.height=0.15", "gate.lift_speed=1.5", "water.b.x_min=0.2",
                    "water.b.x_max=0.5", "water.b.y_max=0.04"});
    const SceneInfo info = build_scene(c, 0.04, 1e5, 1.0, s);
    EXPECT_EQ(info.n_gate, 4 * 15);
    for (Index i = 0; i < s.size(); ++i) {
        const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
        if (s.data(IntField::Kind)[i] == kFluid) {
            EXPECT_FALSE(x > 0.2 && x < 0.24 && y < 0.15);
        }
        // Its whole outline is wetted: the water reaches its faces, its top, and its bottom
        // once it lifts (method.md §7.2).
        if (s.data(IntField::Body)[i] == 1) {
            const bool face = std::abs(x - 0.205) < 1e-9 || std::abs(x - 0.235) < 1e-9 ||
                              std::abs(y - 0.005) < 1e-9 || std::abs(y - 0.145) < 1e-9;
            EXPECT_EQ(s.data(IntField::Kind)[i], face ? kWall : kDummy) << x << " " << y;
        }
    }
}

}  // namespace wcmps
