// SPDX-License-Identifier: MIT
// The water bodies of a case (engine/case/water_keys.cpp, engine/scene/water.*): polygons and
// fills from a seed below a level, where they start (method.md §7.3), and every refusal.
#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/water.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace wcmps {

namespace {
const std::string kTank = R"(
[case]
name = "w"
[tank]
length = 1.0
height = 0.5
[particles]
spacing = 0.01
hydrostatic = false
[eos]
sound_speed = 20.0
[time]
end = 0.1
)";

CaseConfig load(const std::string& text, std::vector<std::string> sets = {}) {
    return load_case_text(kTank + text, "w.toml", ".", sets);
}

std::string refusal(const std::string& text) {
    try {
        load(text);
    } catch (const CaseError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a CaseError for\n" << text;
    return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

/// The fluid particles' positions.
std::vector<scene::Point> fluid(const CaseConfig& c, SceneInfo* info = nullptr) {
    ParticleStore s;
    const SceneInfo i = build_scene(c, 0.04, 1.0e5, 1.0, s);
    if (info) *info = i;
    std::vector<scene::Point> out;
    for (Index k = 0; k < s.size(); ++k)
        if (s.data(IntField::Kind)[k] == kFluid)
            out.emplace_back(s.data(RealField::X)[k], s.data(RealField::Y)[k]);
    return out;
}

// A dam: a wall from the floor at x = 0.4 to 0.44, 0.4 high, and a sill further on.
const std::string kDamAndSill = R"(
[solids.dam]
shape = "box"
x_min = 0.4
x_max = 0.44
y_min = 0.0
y_max = 0.4
[solids.sill]
shape = "polygon"
points = [[0.6, 0.0], [0.7, 0.1], [0.8, 0.0]]
)";
}  // namespace

TEST(WaterKeys, APolygonOfWaterHoldsItsAreaOnTheTanksLattice) {
    // A trapezoid of water, 0.3 m at the bottom and 0.2 m at the top, 0.2 m high: 0.05 m^2.
    const CaseConfig c = load(R"(
[water.wedge]
shape = "polygon"
points = [[0.0, 0.0], [0.3, 0.0], [0.2, 0.2], [0.0, 0.2]]
)");
    ASSERT_EQ(c.water.size(), 1u);
    EXPECT_EQ(c.water[0].x_max, 0.3);
    EXPECT_EQ(c.water[0].y_max, 0.2);
    const auto pts = fluid(c);
    // The lattice points inside it: its area in l0^2 within half a spacing along its sloping face
    // (0.22 m: about 11 points either way).
    EXPECT_NEAR(static_cast<double>(pts.size()), 0.05 / 1e-4, 11.0);
    for (const scene::Point& p : pts) {
        EXPECT_LT(p.y(), 0.2);
        EXPECT_LE(p.x(), 0.3 - 0.5 * p.y());               // inside the sloping face
        EXPECT_NEAR(std::fmod(p.x(), 0.01), 0.005, 1e-9);  // the tank's lattice
    }
}

TEST(WaterKeys, AFillTakesWhatIsConnectedToItsSeedBelowItsLevel) {
    // Behind the dam: the reservoir only. In front: the pool behind the sill, whose crest
    // (0.1 m) keeps it from the space between the dam and the sill.
    const CaseConfig c = load(kDamAndSill + R"(
[water.reservoir]
shape = "fill"
seed = [0.1, 0.1]
level = 0.3
[water.pool]
shape = "fill"
seed = [0.9, 0.02]
level = 0.05
)");
    SceneInfo info;
    const auto pts = fluid(c, &info);
    const WaterBlock& pool = c.water[0];  // name order
    const WaterBlock& res = c.water[1];
    EXPECT_EQ(res.x_max, 0.4);
    EXPECT_EQ(res.y_max, 0.3);
    EXPECT_NEAR(pool.x_min, 0.75, 1e-12);  // where the sill's lee face is 0.05 m high
    int behind = 0, front = 0;
    for (const scene::Point& p : pts) {
        EXPECT_FALSE(p.x() > 0.395 && p.x() < 0.445) << "water in the dam";
        if (p.x() < 0.4) {
            ++behind;
            EXPECT_LT(p.y(), 0.3);
        } else {
            ++front;
            EXPECT_LT(p.y(), 0.05);
            EXPECT_GT(p.x(), 0.75);
        }
    }
    EXPECT_EQ(behind, 40 * 30);  // the column l0/2 from the dam's face (x = 0.395) is water
    EXPECT_GT(front, 0);
}

TEST(WaterKeys, ABadFillIsRefusedNamingTheProblem) {
    EXPECT_HAS(
        refusal(kDamAndSill + "[water.a]\nshape = \"fill\"\nseed = [0.42, 0.1]\nlevel = 0.3\n"),
        "the seed lies inside the solid 'dam'");
    EXPECT_HAS(refusal("[water.a]\nshape = \"fill\"\nseed = [0.1, 0.35]\nlevel = 0.3\n"),
               "the seed lies at or above the level");
    EXPECT_HAS(refusal("[water.a]\nshape = \"fill\"\nseed = [0.1, 0.1]\nlevel = 0.6\n"),
               "the fill would spill over them");
    // A fill reaching an outflow would run out of the tank at once.
    std::string out;
    try {
        load("[water.a]\nshape = \"fill\"\nseed = [0.1, 0.1]\nlevel = 0.3\n",
             {"tank.right=outflow"});
    } catch (const CaseError& e) {
        out = e.what();
    }
    EXPECT_HAS(out, "fills up to the outflow at x = 1 m");
}

TEST(WaterKeys, AKeyOfAnotherShapeOrAMissingOneIsNamed) {
    EXPECT_HAS(
        refusal("[water.a]\nshape = \"fill\"\nseed = [0.1, 0.1]\nlevel = 0.3\nx_max = 0.2\n"),
        "key 'water.a.x_max': has no effect on a fill water body");
    EXPECT_HAS(refusal("[water.a]\nshape = \"fill\"\nseed = [0.1, 0.1]\n"),
               "key 'water.a.level': is required for a fill water body");
    EXPECT_HAS(refusal("[water.a]\nshape = \"polygon\"\npoints = [[0.0, 0.0], [0.2, 0.2], [0.2, "
                       "0.0], [0.0, 0.2]]\n"),
               "key 'water.a.points': the polygon crosses itself at (0.1, 0.1)");
}

}  // namespace wcmps
