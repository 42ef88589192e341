// SPDX-License-Identifier: MIT
#include "engine/scene/water.hpp"

#include <algorithm>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/multi_linestring.hpp>
#include <cmath>

namespace wcmps::scene {

namespace bgi = boost::geometry::index;

Region water_region(const WaterBlock& b) {
    Region r;
    for (const WaterRing& ring : b.region) {
        Polygon::ring_type pts;
        for (const auto& [x, y] : ring.points)
            pts.emplace_back(x, y);
        if (!ring.hole || r.empty()) {
            r.emplace_back();
            r.back().outer() = pts;
        } else {
            r.back().inners().push_back(pts);
        }
    }
    bg::correct(r);
    return r;
}

std::vector<WaterRing> rings_of(const Region& r) {
    std::vector<WaterRing> out;
    const auto add = [&out](const Polygon::ring_type& ring, bool hole) {
        WaterRing w{hole, {}};
        for (const Point& p : ring)
            w.points.push_back({p.x(), p.y()});
        out.push_back(std::move(w));
    };
    for (const Polygon& p : r) {
        add(p.outer(), false);
        for (const auto& h : p.inners())
            add(h, true);
    }
    return out;
}

Region fill_region(const std::vector<Body>& bodies, const SceneFrame& f, Point2 seed, Real level) {
    const Point s(seed[0], seed[1]);
    if (!(seed[1] < level))
        throw GeometryError("the seed lies at or above the level (y = " + std::to_string(seed[1]) +
                            " m, level " + std::to_string(level) + " m)");
    if (seed[0] <= 0 || seed[0] >= f.length || seed[1] <= 0)
        throw GeometryError("the seed lies outside the tank's inner box x = 0.." +
                            std::to_string(f.length) + " m, y > 0");
    Region solid;
    for (const Body& b : bodies) {
        if (bg::within(s, b.region))
            throw GeometryError("the seed lies inside the " + (b.id == kTankBody
                                                                   ? std::string("tank's walls")
                                                                   : "solid '" + b.name + "'"));
        solid = unite(solid, b.region);
    }
    const Region below = subtract(box_region(0, f.length, 0, level), solid);
    for (const Polygon& p : below)
        if (bg::within(s, p)) return Region{p};
    throw GeometryError("the seed lies on the outline of a solid");
}

Real water_surface(const WaterBlock& b, Real x) {
    if (b.shape == WaterShape::Box) return b.y_max;
    if (b.shape == WaterShape::Fill) return b.level;
    using Line = bg::model::linestring<Point>;
    Line up{{x, b.y_min - 1}, {x, b.y_max + 1}};
    bg::model::multi_linestring<Line> parts;
    bg::intersection(up, water_region(b), parts);
    Real top = b.y_min;
    for (const Line& l : parts)
        for (const Point& p : l)
            top = std::max(top, p.y());
    return top;
}

WaterClearance::WaterClearance(const std::vector<Body>& bodies, const SceneFrame& f)
    : clearance_((Real(0.5) - Real(1e-6)) * f.l0) {
    for (const Body& b : bodies) {
        covers_.emplace_back(b.region, -f.wall - f.l0, f.length + f.wall + f.l0, Real(0));
        for (const Segment& s : boundary_segments(b.region)) {
            tree_.insert({Box(Point(std::min(s.a.x(), s.b.x()), std::min(s.a.y(), s.b.y())),
                              Point(std::max(s.a.x(), s.b.x()), std::max(s.a.y(), s.b.y()))),
                          outline_.size()});
            outline_.push_back(s);
        }
    }
}

bool WaterClearance::allows(Real x, Real y) const {
    const Point p(x, y);
    const Real c = clearance_;
    std::vector<std::pair<Box, std::size_t>> hits;
    tree_.query(bgi::intersects(Box(Point(x - c, y - c), Point(x + c, y + c))),
                std::back_inserter(hits));
    for (const auto& [box, k] : hits) {
        const Point q = nearest_point(p, outline_[k]);
        if (std::hypot(q.x() - x, q.y() - y) < c) return false;
    }
    // Farther than l0/2 from every outline: inside a body or outside all of them.
    return std::none_of(covers_.begin(), covers_.end(),
                        [&p](const RowCover& r) { return r.covers(p); });
}

}  // namespace wcmps::scene
