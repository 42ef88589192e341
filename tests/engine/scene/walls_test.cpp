// SPDX-License-Identifier: MIT
// The walls of any shape (engine/scene/walls.*, method.md §7.2): the kernel support behind every
// wetted face covered at every kind of corner, no gap in the wall layer, the distance the wall
// particles keep, their bodies and normals.
#include "engine/scene/walls.hpp"

#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/water.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

namespace wcmps {

namespace {
constexpr Real kL0 = 0.01, kRe = 0.04;

/// A 1 m x 0.6 m tank (l0 = 0.01 m) with 0.35 m of water around the solids of `solids`.
CaseConfig tank_case(const std::string& solids, Real length = 1.0) {
    std::ostringstream text;
    text << "[case]\nname = \"w\"\n[tank]\nlength = " << length << "\nheight = 0.6\n"
         << "[water.a]\nx_min = 0.0\nx_max = " << length << "\ny_max = 0.35\n"
         << "[particles]\nspacing = 0.01\nhydrostatic = false\n[time]\nend = 1.0\n"
         << solids;
    return load_case_text(text.str(), "walls.toml", ".", {});
}

struct Built {
    CaseConfig c;
    ParticleStore store;
    SceneInfo info;
    scene::SceneFrame frame;
    std::vector<scene::Body> bodies;
    std::vector<scene::WetSegment> wet;
};

Built build(const std::string& solids, Real length = 1.0) {
    Built b{tank_case(solids, length), {}, {}, {}, {}, {}};
    b.info = build_scene(b.c, kRe, 1e5, 1.0, b.store);
    b.frame = scene::scene_frame(b.c, b.info.length, b.info.wall_layers);
    b.bodies = scene::scene_bodies(b.c, b.frame);
    b.wet = scene::wetted_boundary(b.bodies, b.frame);
    return b;
}

/// The positions of the wall and dummy particles, on a grid of l0/2 (the lattice's nodes lie at
/// odd multiples of it).
std::set<std::pair<long long, long long>> solid_nodes(const ParticleStore& s) {
    std::set<std::pair<long long, long long>> out;
    for (Index i = 0; i < s.size(); ++i)
        if (s.data(IntField::Kind)[i] != kFluid)
            out.insert({std::llround(s.data(RealField::X)[i] / (0.5 * kL0)),
                        std::llround(s.data(RealField::Y)[i] / (0.5 * kL0))});
    return out;
}

// The scenes the tests walk through: every kind of corner.
const double kTan15 = std::tan(15 * std::numbers::pi / 180);
const double kTan30 = std::tan(30 * std::numbers::pi / 180);
struct Scene {
    std::string name, solids;
};
std::vector<Scene> scenes() {
    std::ostringstream wedge, notch, slope;
    wedge << "[solids.wedge]\nshape = \"polygon\"\npoints = [[0.45, 0.0], [0.55, 0.0], [0.5, "
          << 0.05 / kTan15 << "]]\n";
    // The water's 30-degree wedge between the floor and an overhang rising to the left.
    notch << "[solids.overhang]\nshape = \"polygon\"\npoints = [[0.3, 0.0], [0.6, 0.0], [0.6, "
             "0.3], [0.04, 0.3], [0.04, "
          << 0.26 * kTan30 << "]]\n";
    slope << "[solids.beach]\nshape = \"polyline\"\npoints = [[0.2, 0.0], [0.8, " << 0.6 * kTan30
          << "]]\n";
    return {
        {"box on the floor",
         "[solids.box]\nshape = \"box\"\nx_min = 0.3\nx_max = 0.4\ny_min = 0.0\ny_max = 0.1\n"},
        {"box off the lattice",
         "[solids.box]\nshape = \"box\"\nx_min = 0.3033\nx_max = "
         "0.4047\ny_min = 0.0\ny_max = 0.1033\n"},
        {"step at the right wall",
         "[solids.step]\nshape = \"box\"\nx_min = 0.6\nx_max = 1.0\ny_min = 0.0\ny_max = 0.1\n"},
        {"30-degree solid wedge", wedge.str()},
        {"30-degree water wedge", notch.str()},
        {"plate of 4 l0 wetted all round",
         "[solids.plate]\nshape = \"box\"\nx_min = 0.5\nx_max = 0.54\ny_min = 0.05\ny_max = "
         "0.25\n"},
        {"plate of 1.3 l0 off the lattice",
         "[solids.plate]\nshape = \"box\"\nx_min = 0.5012\nx_max = 0.5142\ny_min = 0.05\ny_max "
         "= 0.25\n"},
        {"30-degree slope", slope.str()},
        {"cylinder", "[solids.pile]\nshape = \"circle\"\ncentre = [0.5, 0.3]\nradius = 0.053\n"},
    };
}
}  // namespace

TEST(Walls, ATankOffTheLatticeKeepsItsRightCornerBlock) {
    // The right wall lies on the lattice of its own face (as before scenes): its corner column
    // 0.67 l0 beyond the floor's last node is kept.
    ParticleStore s;
    const CaseConfig c = tank_case("", 0.5033);
    build_scene(c, kRe, 1e5, 1.0, s);
    int corner = 0;
    for (Index i = 0; i < s.size(); ++i)
        corner += std::abs(s.data(RealField::X)[i] - (0.5033 + 0.005)) < 1e-9 &&
                  s.data(RealField::Y)[i] < 0;
    EXPECT_EQ(corner, 4);
}

TEST(Walls, EveryLatticeNodeOfASolidWithinReOfTheWaterIsAParticleAtEveryCorner) {
    // The kernel support of a particle anywhere the water may be (outside the solids, l0/2 from
    // their outlines) holds every lattice node of the solids within re: the band is deep enough
    // behind every face, at convex and concave corners, wedges, plates and curves.
    std::mt19937 rng(7);
    for (const Scene& sc : scenes()) {
        const Built b = build(sc.solids);
        const auto nodes = solid_nodes(b.store);
        const scene::Region solid = scene::fixed_union(b.bodies);
        const scene::WaterClearance clear(b.bodies, b.frame);
        std::uniform_real_distribution<Real> ux(0, 1.0), uy(0, 0.6);
        int tried = 0, missing = 0;
        while (tried < 3000) {
            const Real fx = ux(rng), fy = uy(rng);
            if (!clear.allows(fx, fy)) continue;
            ++tried;
            for (int i = -5; i <= 5; ++i)
                for (int j = -5; j <= 5; ++j) {
                    const Real nx = (std::floor(fx / kL0) + i + 0.5) * kL0;
                    const Real ny = (std::floor(fy / kL0) + j + 0.5) * kL0;
                    if (std::hypot(nx - fx, ny - fy) >= kRe) continue;
                    if (!scene::bg::covered_by(scene::Point(nx, ny), solid)) continue;
                    const bool found = nodes.count(
                        {std::llround(nx / (0.5 * kL0)), std::llround(ny / (0.5 * kL0))});
                    if (!found && missing < 5)
                        ADD_FAILURE() << sc.name << ": no particle at " << nx << ", " << ny
                                      << " within re of " << fx << ", " << fy;
                    missing += !found;
                }
        }
        EXPECT_EQ(missing, 0) << sc.name;
    }
}

TEST(Walls, TheWallLayerFollowsEveryWettedFaceWithoutAGap) {
    // Walking along the wetted boundary in steps of l0/10, the nearest wall-layer particle
    // moves by at most one lattice diagonal (sqrt 2 l0) at a time: the wall layer is a chain of
    // neighbours along every face and round every corner, with no opening between two of its
    // particles wider than the lattice's diagonal. And no face point lies farther than sqrt 2 l0
    // from the wall layer, except near the tips of convex corners sharper than a right angle,
    // where the solid holds no lattice node (the 30-degree wedge's tip: within 2 l0 / tan 15).
    for (const Scene& sc : scenes()) {
        const Built b = build(sc.solids);
        std::vector<scene::Point> walls;
        for (Index i = 0; i < b.store.size(); ++i)
            if (b.store.data(IntField::Kind)[i] == kWall)
                walls.emplace_back(b.store.data(RealField::X)[i], b.store.data(RealField::Y)[i]);
        const auto nearest = [&](const scene::Point& p, Real& d) {
            std::size_t best = 0;
            d = 1e300;
            for (std::size_t k = 0; k < walls.size(); ++k) {
                const Real e = std::hypot(walls[k].x() - p.x(), walls[k].y() - p.y());
                if (e < d) {
                    d = e;
                    best = k;
                }
            }
            return best;
        };
        Real worst_step = 0, worst_far = 0;
        for (const scene::WetSegment& w : b.wet) {
            if (w.body == 0) continue;  // the tank's own faces: tested with the box cases
            const Real len = std::hypot(w.s.b.x() - w.s.a.x(), w.s.b.y() - w.s.a.y());
            const int n = std::max(1, static_cast<int>(std::ceil(len / (0.1 * kL0))));
            Real d = 0;
            std::size_t prev = nearest(w.s.a, d);
            for (int k = 0; k <= n; ++k) {
                const Real t = static_cast<Real>(k) / n;
                const scene::Point p(w.s.a.x() + t * (w.s.b.x() - w.s.a.x()),
                                     w.s.a.y() + t * (w.s.b.y() - w.s.a.y()));
                const std::size_t cur = nearest(p, d);
                const bool tip = sc.name == "30-degree solid wedge" &&
                                 std::hypot(p.x() - 0.5, p.y() - 0.05 / kTan15) < 2 * kL0 / kTan15;
                if (!tip) worst_far = std::max(worst_far, d);
                worst_step = std::max(worst_step, std::hypot(walls[cur].x() - walls[prev].x(),
                                                             walls[cur].y() - walls[prev].y()));
                prev = cur;
            }
        }
        EXPECT_LE(worst_step, std::sqrt(2.0) * kL0 * (1 + 1e-9)) << sc.name;
        EXPECT_LE(worst_far, std::sqrt(2.0) * kL0 * (1 + 1e-9)) << sc.name;
    }
}

TEST(Walls, NoTwoParticlesComeCloserThanTheStatedBound) {
    // One lattice: wall and dummy particles l0 apart; every particle, the water's included, at
    // least kMinWallGap l0 = l0/2 from every other (the water keeps l0/2 from every outline).
    for (const Scene& sc : scenes()) {
        const Built b = build(sc.solids);
        const ParticleStore& s = b.store;
        Real worst_solid = 1e300, worst_any = 1e300;
        for (Index i = 0; i < s.size(); ++i)
            for (Index j = i + 1; j < s.size(); ++j) {
                const Real dx = s.data(RealField::X)[i] - s.data(RealField::X)[j];
                const Real dy = s.data(RealField::Y)[i] - s.data(RealField::Y)[j];
                if (std::abs(dx) > kL0 || std::abs(dy) > kL0) continue;
                const Real d = std::hypot(dx, dy);
                worst_any = std::min(worst_any, d);
                if (s.data(IntField::Kind)[i] != kFluid && s.data(IntField::Kind)[j] != kFluid)
                    worst_solid = std::min(worst_solid, d);
            }
        EXPECT_GE(worst_solid, kL0 * (1 - 1e-9)) << sc.name;
        EXPECT_GE(worst_any, scene::kMinWallGap * kL0 * (1 - 1e-9)) << sc.name;
    }
}

TEST(Walls, NormalsPointFromTheNearestFacePointIntoTheWall) {
    for (const Scene& sc : scenes()) {
        const Built b = build(sc.solids);
        const scene::Region solid = scene::fixed_union(b.bodies);
        const ParticleStore& s = b.store;
        for (Index i = 0; i < s.size(); ++i) {
            const Real nx = s.data(RealField::WallNx)[i], ny = s.data(RealField::WallNy)[i];
            if (s.data(IntField::Kind)[i] != kWall) {
                EXPECT_EQ(nx * nx + ny * ny, 0.0);
                continue;
            }
            EXPECT_NEAR(nx * nx + ny * ny, 1.0, 1e-12) << sc.name;
            // The normal points from the nearest wetted point q to the particle (the mean of
            // the directions where two faces are equally near): into the solid of each such
            // face, or of one of them at a corner.
            const scene::Point p(s.data(RealField::X)[i], s.data(RealField::Y)[i]);
            Real d = 1e300;
            for (const scene::WetSegment& w : b.wet) {
                const scene::Point q = scene::nearest_point(p, w.s);
                d = std::min(d, std::hypot(q.x() - p.x(), q.y() - p.y()));
            }
            Real best = -1e300;
            for (const scene::WetSegment& w : b.wet) {
                const scene::Point q = scene::nearest_point(p, w.s);
                if (std::hypot(q.x() - p.x(), q.y() - p.y()) > d + 1e-9 * kL0) continue;
                const Real inx = -(w.s.b.y() - w.s.a.y()), iny = w.s.b.x() - w.s.a.x();
                best = std::max(best, (nx * inx + ny * iny) / std::hypot(inx, iny));
            }
            EXPECT_GT(best, 0.5) << sc.name << ": " << p.x() << ", " << p.y();
        }
    }
}

TEST(Walls, ABoxOnTheLatticeHasAxisNormalsOnItsFacesAndDiagonalsAtItsCorners) {
    const Built b = build(scenes()[0].solids);  // the box [0.3, 0.4] x [0, 0.1] on the floor
    const ParticleStore& s = b.store;
    int faces = 0, corners = 0;
    for (Index i = 0; i < s.size(); ++i) {
        if (s.data(IntField::Kind)[i] != kWall || s.data(IntField::Body)[i] != 2) continue;
        const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
        const Real nx = s.data(RealField::WallNx)[i], ny = s.data(RealField::WallNy)[i];
        const bool left = std::abs(x - 0.305) < 1e-9, right = std::abs(x - 0.395) < 1e-9;
        const bool top = std::abs(y - 0.095) < 1e-9;
        if (top && (left || right)) {
            // The convex corners: the nearest face point is the corner itself.
            EXPECT_EQ(nx, left ? std::sqrt(0.5) : -std::sqrt(0.5));
            EXPECT_EQ(ny, -std::sqrt(0.5));
            ++corners;
        } else if (top) {
            EXPECT_EQ(nx, 0.0);
            EXPECT_EQ(ny, -1.0);
            ++faces;
        } else {
            EXPECT_TRUE(left || right) << x << " " << y;
            EXPECT_EQ(nx, left ? 1.0 : -1.0);
            EXPECT_EQ(ny, 0.0);
            ++faces;
        }
    }
    EXPECT_EQ(corners, 2);
    EXPECT_EQ(faces, 8 + 9 + 9);  // the top between the corners, the two sides below them
}

TEST(Walls, EachParticleBelongsToTheBodyOfTheNearestWettedFace) {
    // A box on the floor: the floor under it is no longer wetted, its nodes there go to the
    // box where its face is nearer, or are left out where they lie deeper than the band.
    const Built b = build(scenes()[0].solids);
    const ParticleStore& s = b.store;
    for (Index i = 0; i < s.size(); ++i) {
        if (s.data(IntField::Kind)[i] == kFluid) continue;
        const scene::Point p(s.data(RealField::X)[i], s.data(RealField::Y)[i]);
        Real best = 1e300;
        std::int32_t body = -1;
        for (const scene::WetSegment& w : b.wet) {
            const scene::Point q = scene::nearest_point(p, w.s);
            const Real d = std::hypot(q.x() - p.x(), q.y() - p.y());
            if (d < best || (d == best && w.body < body)) {
                best = d;
                body = w.body;
            }
        }
        EXPECT_EQ(s.data(IntField::Body)[i], body) << p.x() << " " << p.y();
    }
    // The nodes in the middle of the box, 5 l0 from its faces, lie deeper than the band: left
    // out.
    for (Index i = 0; i < s.size(); ++i) {
        const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
        EXPECT_FALSE(x > 0.345 && x < 0.355 && y > 0.04 && y < 0.06);
    }
    EXPECT_EQ(b.info.bodies.size(), 2u);
    EXPECT_EQ(b.info.bodies[1].name, "box");
}

TEST(Walls, ThePlateWettedAllRoundHasAWallLayerOnEveryFace) {
    const Built b = build(scenes()[5].solids);  // [0.5, 0.54] x [0.05, 0.25]
    const ParticleStore& s = b.store;
    int left = 0, right = 0, bottom = 0, top = 0;
    for (Index i = 0; i < s.size(); ++i) {
        if (s.data(IntField::Body)[i] != 2) continue;
        const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
        const bool wall = s.data(IntField::Kind)[i] == kWall;
        if (std::abs(x - 0.505) < 1e-9) left += wall;
        if (std::abs(x - 0.535) < 1e-9) right += wall;
        if (std::abs(y - 0.055) < 1e-9) bottom += wall;
        if (std::abs(y - 0.245) < 1e-9) top += wall;
    }
    EXPECT_EQ(left, 20);
    EXPECT_EQ(right, 20);
    EXPECT_EQ(bottom, 4);
    EXPECT_EQ(top, 4);
}

}  // namespace wcmps
