// SPDX-License-Identifier: MIT
// The scene's regions (engine/scene/geometry.*): shapes and their refusals, rotation, the two
// distances the walls use, and the row intervals the lattice is tested against.
#include "engine/scene/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace wcmps::scene {

namespace {
std::string refusal(const Points& outer, const std::vector<Points>& holes = {}) {
    try {
        polygon_region(outer, holes);
    } catch (const GeometryError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Geometry, APolygonIsClosedAndOrientedWhateverTheOrderOfItsPoints) {
    const Region cw = polygon_region({{0, 0}, {0, 1}, {2, 1}, {2, 0}}, {});
    const Region ccw = polygon_region({{0, 0}, {2, 0}, {2, 1}, {0, 1}, {0, 0}}, {});
    EXPECT_DOUBLE_EQ(area(cw), 2.0);
    EXPECT_DOUBLE_EQ(area(ccw), 2.0);
    const Region holed =
        polygon_region({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}});
    EXPECT_DOUBLE_EQ(area(holed), 15.0);
    std::string why;
    EXPECT_TRUE(bg::is_valid(holed, why)) << why;
}

TEST(Geometry, ABadPolygonIsRefusedSayingWhatIsWrongAndWhere) {
    EXPECT_EQ(refusal({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "crosses itself at (0.5, 0.5)");
    EXPECT_EQ(refusal({{0, 0}, {1, 0}, {2, 0}}), "has zero area");
    EXPECT_EQ(refusal({{0, 0}, {1, 0}, {0, 0}}), "has fewer than 3 distinct points");
    EXPECT_EQ(refusal({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{{2, 2}, {3, 2}, {3, 3}}}),
              "has a hole outside its outer ring");
}

TEST(Geometry, ACircleDepartsFromItsRadiusByLessThanTheTolerance) {
    const Region c = circle_region(1.0, 2.0, 0.05, 1e-4);
    const Real expected = std::numbers::pi * 0.05 * 0.05;
    // The inscribed polygon: area below the circle's by at most 2 tolerance / r of it.
    EXPECT_LT(area(c), expected);
    EXPECT_GT(area(c), expected * (1 - 2 * 1e-4 / 0.05));
    const Point m = centroid(c);
    EXPECT_NEAR(m.x(), 1.0, 1e-12);
    EXPECT_NEAR(m.y(), 2.0, 1e-12);
}

TEST(Geometry, APolylineClosedBelowIsTheAreaUnderIt) {
    // A slope from (1, 0.2) to (3, 1.2) closed to y = -0.1: a trapezoid.
    const Region r = closed_polyline_region({{1, 0.2}, {3, 1.2}}, CloseSide::Below, -0.1);
    EXPECT_NEAR(area(r), 2 * (0.3 + 1.3) / 2, 1e-12);
    const Region wall = closed_polyline_region({{2, 0}, {2.5, 1}}, CloseSide::Right, 4);
    EXPECT_NEAR(area(wall), (2 + 1.5) / 2, 1e-12);
}

TEST(Geometry, APolylineOutOfOrderOrAcrossItsLevelIsRefused) {
    const auto why = [](const Points& line, CloseSide side, Real level) -> std::string {
        try {
            closed_polyline_region(line, side, level);
        } catch (const GeometryError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(why({{0, 1}}, CloseSide::Below, 0), "has fewer than 2 points");
    EXPECT_NE(
        why({{0, 1}, {2, 1}, {1, 1}}, CloseSide::Below, 0).find("point 3 does not have a larger x"),
        std::string::npos);
    EXPECT_NE(why({{0, 1}, {1, -0.5}, {2, 1}}, CloseSide::Below, 0)
                  .find("point 2 lies at or below the level"),
              std::string::npos);
    EXPECT_EQ(why({{0, 1}, {1, 2}}, CloseSide::Left, -1), "");
}

TEST(Geometry, RotationAboutAPivotThenAShift) {
    const Region r = transformed(box_region(1, 3, 0, 1), 90, Point(1, 0), Point(0.5, 0));
    EXPECT_NEAR(area(r), 2.0, 1e-12);
    bg::model::box<Point> b;
    bg::envelope(r, b);
    EXPECT_NEAR(b.min_corner().x(), 0.5, 1e-12);  // x' = 1 - y + 0.5
    EXPECT_NEAR(b.max_corner().x(), 1.5, 1e-12);
    EXPECT_NEAR(b.min_corner().y(), 0.0, 1e-12);  // y' = x - 1
    EXPECT_NEAR(b.max_corner().y(), 2.0, 1e-12);
}

TEST(Geometry, UnionAndDifference) {
    const Region a = box_region(0, 2, 0, 1), b = box_region(1, 3, 0, 1);
    EXPECT_NEAR(area(unite(a, b)), 3.0, 1e-12);
    EXPECT_NEAR(area(subtract(a, b)), 1.0, 1e-12);
    EXPECT_NEAR(area(intersection(a, b)), 1.0, 1e-12);
    const Region ring = subtract(box_region(0, 4, 0, 4), box_region(1, 3, 1, 3));
    EXPECT_NEAR(area(ring), 12.0, 1e-12);
    EXPECT_EQ(boundary_segments(ring).size(), 8u);
}

TEST(Geometry, TheMaximumNormDistanceMatchesASampledMinimum) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> u(-1, 1);
    for (int trial = 0; trial < 200; ++trial) {
        const Segment s{{u(rng), u(rng)}, {u(rng), u(rng)}};
        const Point p(u(rng), u(rng));
        Real sampled = 1e300;
        for (int k = 0; k <= 20000; ++k) {
            const Real t = k / 20000.0;
            const Real x = s.a.x() + t * (s.b.x() - s.a.x()), y = s.a.y() + t * (s.b.y() - s.a.y());
            sampled = std::min(sampled, std::max(std::abs(x - p.x()), std::abs(y - p.y())));
        }
        const Real d = linf_distance(p, s);
        EXPECT_LE(d, sampled + 1e-12);
        EXPECT_GE(d, sampled - 4e-4);  // the sampling's step
        const Point q = nearest_point(p, s);
        EXPECT_NEAR(bg::distance(q, p), bg::distance(p, bg::model::segment<Point>(s.a, s.b)),
                    1e-12);
    }
}

TEST(Geometry, SegmentsKeepTheSolidOnTheirLeft) {
    const Region holed =
        polygon_region({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}});
    for (const Segment& s : boundary_segments(holed)) {
        const Point m((s.a.x() + s.b.x()) / 2, (s.a.y() + s.b.y()) / 2);
        const Real lx = -(s.b.y() - s.a.y()), ly = s.b.x() - s.a.x();
        const Real len = std::hypot(lx, ly);
        EXPECT_TRUE(bg::within(Point(m.x() + 1e-3 * lx / len, m.y() + 1e-3 * ly / len), holed));
        EXPECT_FALSE(bg::within(Point(m.x() - 1e-3 * lx / len, m.y() - 1e-3 * ly / len), holed));
    }
}

TEST(Geometry, RowIntervalsAgreeWithThePointInRegionTest) {
    // A holed polygon united with a slanted box: the lattice's rows against covered_by.
    const Region r =
        unite(polygon_region({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}),
              transformed(box_region(3, 6, 1, 2), 30, Point(3, 1), Point(0, 0)));
    const RowCover cover(r, -1, 7, 0);
    int inside = 0;
    for (int j = 0; j < 120; ++j)
        for (int i = 0; i < 160; ++i) {
            const Point p(-0.975 + i * 0.05, -0.975 + j * 0.05);
            EXPECT_EQ(cover.covers(p), bg::covered_by(p, r)) << p.x() << " " << p.y();
            inside += cover.covers(p);
        }
    EXPECT_GT(inside, 5000);
}

}  // namespace wcmps::scene
