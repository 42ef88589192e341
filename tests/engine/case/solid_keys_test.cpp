// SPDX-License-Identifier: MIT
// The solids of a case (engine/case/solid_keys.cpp): the keys of each shape, the profile files,
// and every refusal naming the key (or the file and line) and the problem.
#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace wcmps {

namespace {
const std::string kTank = R"(
[case]
name = "s"
[tank]
length = 1.0
height = 0.5
[water.a]
x_min = 0.0
x_max = 0.3
y_max = 0.2
[particles]
spacing = 0.01
[time]
end = 0.1
)";

CaseConfig load(const std::string& solids, const std::string& dir = ".") {
    return load_case_text(kTank + solids, "s.toml", dir, {});
}

/// The CaseError message of a case with these solids (fails the test if it loads).
std::string refusal(const std::string& solids, const std::string& dir = ".") {
    try {
        load(solids, dir);
    } catch (const CaseError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a CaseError for\n" << solids;
    return "";
}

/// A folder with the file `name` holding `text`.
std::string folder_with(const std::string& name, const std::string& text) {
    static int k = 0;
    const auto dir = test::scratch_root("solid_keys") / std::to_string(k++);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / name) << text;
    return dir.string();
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)
}  // namespace

TEST(SolidKeys, EveryShapeLoadsWithItsKeys) {
    const CaseConfig c = load(R"(
[solids.block]
shape = "box"
x_min = 0.5
x_max = 0.6
y_min = 0.0
y_max = 0.1
rotate = 10.0
[solids.frame]
shape = "polygon"
points = [[0.7, 0.0], [0.9, 0.0], [0.9, 0.2], [0.7, 0.2]]
holes = [[[0.75, 0.05], [0.85, 0.05], [0.85, 0.15], [0.75, 0.15]]]
[solids.pile]
shape = "circle"
centre = [0.4, 0.3]
radius = 0.03
offset = [0.01, 0.0]
[solids.bed]
shape = "polyline"
points = [[0.0, 0.02], [1.0, 0.04]]
close = "below"
)");
    ASSERT_EQ(c.solids.size(), 4u);  // in name order
    EXPECT_EQ(c.solids[0].name, "bed");
    EXPECT_EQ(c.solids[0].shape, SolidShape::Polyline);
    EXPECT_EQ(c.solids[0].points.size(), 2u);
    EXPECT_EQ(c.solids[1].name, "block");
    EXPECT_EQ(c.solids[1].rotate, 10.0);
    EXPECT_EQ(c.solids[2].holes.size(), 1u);
    EXPECT_EQ(c.solids[3].radius, 0.03);
    EXPECT_EQ(c.solids[3].offset[0], 0.01);
    // The resolved case loads to the same configuration (--print-case, checkpoints).
    const CaseConfig again = load_case_text(c.toml_text, "again.toml", ".", {});
    EXPECT_EQ(again.solids, c.solids);
}

TEST(SolidKeys, AProfileIsReadFromItsCsvRelativeToTheCaseFolder) {
    const std::string dir =
        folder_with("bed.csv", "\xEF\xBB\xBFx_m,y_m\n0.0,0.01\n0.5,0.05\n\n1.0,0.02,\n");
    const CaseConfig c = load("[solids.bed]\nshape = \"profile\"\nfile = \"bed.csv\"\n", dir);
    ASSERT_EQ(c.solids.size(), 1u);
    ASSERT_EQ(c.solids[0].points.size(), 3u);
    EXPECT_EQ(c.solids[0].points[1][0], 0.5);
    EXPECT_EQ(c.solids[0].points[1][1], 0.05);
}

TEST(SolidKeys, AProfileThatIsNotNumericOrNotSortedIsRefusedNamingTheFileAndLine) {
    const std::string bad = folder_with("bed.csv", "x_m,y_m\n0.0,0.01\n0.5,abc\n");
    const std::string e1 = refusal("[solids.bed]\nshape = \"profile\"\nfile = \"bed.csv\"\n", bad);
    EXPECT_HAS(e1, "solids.bed.file");
    EXPECT_HAS(e1, "bed.csv:3: expected two numbers x_m, y_m, got '0.5,abc'");
    const std::string unsorted = folder_with("bed.csv", "x_m,y_m\n0.0,0.01\n0.5,0.02\n0.4,0.03\n");
    const std::string e2 =
        refusal("[solids.bed]\nshape = \"profile\"\nfile = \"bed.csv\"\n", unsorted);
    EXPECT_HAS(e2, "bed.csv:4: x = 0.4 does not increase (the row before: 0.5)");
    const std::string e3 = refusal("[solids.bed]\nshape = \"profile\"\nfile = \"none.csv\"\n");
    EXPECT_HAS(e3, "cannot open the profile");
}

TEST(SolidKeys, ABadShapeIsRefusedNamingItsKeyAndTheProblem) {
    const std::string cross = refusal(
        "[solids.s]\nshape = \"polygon\"\npoints = [[0.2, 0.0], [0.4, 0.2], [0.4, 0.0], [0.2, "
        "0.2]]\n");
    EXPECT_HAS(cross, "key 'solids.s.points'");
    EXPECT_HAS(cross, "the polygon crosses itself at (0.3, 0.1)");
    const std::string flat =
        refusal("[solids.s]\nshape = \"polygon\"\npoints = [[0.2, 0.1], [0.4, 0.1], [0.6, 0.1]]\n");
    EXPECT_HAS(flat, "the polygon has zero area");
    const std::string one = refusal("[solids.s]\nshape = \"polyline\"\npoints = [[0.2, 0.1]]\n");
    EXPECT_HAS(one, "key 'solids.s.points'");
    EXPECT_HAS(one, "the polyline has fewer than 2 points");
    const std::string pair =
        refusal("[solids.s]\nshape = \"polyline\"\npoints = [[0.2, 0.1], [0.3]]\n");
    EXPECT_HAS(pair, "point 2: a point must be [x, y]");
    const std::string box = refusal(
        "[solids.s]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.4\ny_min = 0.0\ny_max = 0.1\n");
    EXPECT_HAS(box, "key 'solids.s.x_max'");
    EXPECT_HAS(box, "must exceed x_min");
}

TEST(SolidKeys, AKeyTheShapeDoesNotUseOrOneItNeedsIsNamed) {
    const std::string extra = refusal(
        "[solids.s]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.6\ny_min = 0.0\ny_max = 0.1\n"
        "radius = 0.1\n");
    EXPECT_HAS(extra, "key 'solids.s.radius'");
    EXPECT_HAS(extra, "has no effect on a box solid");
    const std::string missing = refusal("[solids.s]\nshape = \"circle\"\nradius = 0.1\n");
    EXPECT_HAS(missing, "key 'solids.s.centre'");
    EXPECT_HAS(missing, "is required for a circle solid");
    const std::string unknown = refusal("[solids.s]\nshape = \"star\"\n");
    EXPECT_HAS(unknown, "solids.s.shape");
}

TEST(SolidKeys, ASolidOutsideTheTankOrOverTheGateIsRefused) {
    const std::string out = refusal(
        "[solids.s]\nshape = \"box\"\nx_min = 1.5\nx_max = 1.6\ny_min = 0.0\ny_max = 0.1\n");
    EXPECT_HAS(out, "key 'solids.s.shape'");
    EXPECT_HAS(out, "lies outside the tank");
    const std::string gate = refusal(
        "[gate]\nx = 0.3\nheight = 0.3\nlift_speed = 1.0\n"
        "[solids.s]\nshape = \"box\"\nx_min = 0.31\nx_max = 0.5\ny_min = 0.0\ny_max = 0.1\n");
    EXPECT_HAS(gate, "overlaps the gate");
}

TEST(SolidKeys, CombinationsNameTheirParts) {
    const CaseConfig c = load(R"(
[solids.frame]
shape = "box"
x_min = 0.5
x_max = 0.7
y_min = 0.0
y_max = 0.2
subtract = ["window"]
add = ["roof"]
[solids.window]
shape = "circle"
centre = [0.6, 0.1]
radius = 0.03
[solids.roof]
shape = "polygon"
points = [[0.5, 0.2], [0.7, 0.2], [0.6, 0.3]]
)");
    ParticleStore s;
    const SceneInfo info = build_scene(c, 0.04, 1e5, 1.0, s);
    ASSERT_EQ(info.bodies.size(), 2u);  // the tank and the frame: its parts are no bodies
    EXPECT_EQ(info.bodies[1].name, "frame");
    const std::string unknown = refusal(
        "[solids.s]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.6\ny_min = 0.0\ny_max = 0.1\n"
        "add = [\"t\"]\n");
    EXPECT_HAS(unknown, "key 'solids.s.add'");
    EXPECT_HAS(unknown, "there is no solid 't'");
    const std::string loop = refusal(
        "[solids.s]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.6\ny_min = 0.0\ny_max = 0.1\n"
        "add = [\"t\"]\n"
        "[solids.t]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.6\ny_min = 0.0\ny_max = 0.2\n"
        "subtract = [\"s\"]\n");
    EXPECT_HAS(loop, "circular");
    const std::string empty = refusal(
        "[solids.s]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.6\ny_min = 0.0\ny_max = 0.1\n"
        "subtract = [\"t\"]\n"
        "[solids.t]\nshape = \"box\"\nx_min = 0.4\nx_max = 0.7\ny_min = 0.0\ny_max = 0.2\n");
    EXPECT_HAS(empty, "nothing is left of it");
}

TEST(SolidKeys, ASensorOnABodyMustLieOnItsFace) {
    const std::string box =
        "[solids.s]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.6\ny_min = 0.0\ny_max = 0.1\n";
    const std::string far = refusal(box +
                                    "[probes.p]\nkind = \"wall_pressure\"\nsolid = \"s\"\nat = "
                                    "[0.55, 0.13]\ndiameter = 0.0\n");
    EXPECT_HAS(far, "key 'probes.p.at'");
    EXPECT_HAS(far, "lies 0.03 m from the wetted outline of 's', more than l0 = 0.01 m");
    const std::string none = refusal(
        box +
        "[probes.p]\nkind = \"wall_pressure\"\nsolid = \"t\"\nat = [0.55, 0.1]\ndiameter = 0.0\n");
    EXPECT_HAS(none, "there is no body 't' (the bodies: tank, s)");
    const std::string both = refusal(box +
                                     "[probes.p]\nkind = \"wall_pressure\"\nsolid = \"s\"\nat = "
                                     "[0.55, 0.1]\ny = 0.1\ndiameter = 0.0\n");
    EXPECT_HAS(both, "key 'probes.p.y': has no effect on a sensor on a body");
    const std::string lone =
        refusal("[probes.p]\nkind = \"wall_pressure\"\nat = [0.55, 0.1]\ndiameter = 0.0\n");
    EXPECT_HAS(lone, "key 'probes.p.at'");
}

TEST(SolidKeys, WaterOverASolidIsClippedAndTheBannerSaysSo) {
    const CaseConfig c =
        load("[solids.s]\nshape = \"box\"\nx_min = 0.1\nx_max = 0.2\ny_min = 0.0\ny_max = 0.1\n");
    ParticleStore s;
    const SceneInfo info = build_scene(c, 0.04, 1e5, 1.0, s);
    // The block is 30 x 20 lattice points; the box covers 10 x 10 of them, and the water keeps
    // l0/2 from its faces: the lattice points at l0/2 from them stay.
    EXPECT_EQ(info.n_fluid, 30 * 20 - 10 * 10);
    ASSERT_EQ(info.notes.size(), 1u);
    EXPECT_HAS(info.notes[0], "water.a: 100 lattice points");
    EXPECT_FALSE(info.truncated);
    EXPECT_HAS(info.truncation_note, "tank.truncate is off");
}

}  // namespace wcmps
