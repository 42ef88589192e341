// SPDX-License-Identifier: MIT
#include "engine/scene/water.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::scene {

namespace bgi = boost::geometry::index;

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
