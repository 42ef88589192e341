// SPDX-License-Identifier: MIT
#include "engine/scene/geometry.hpp"

#include <algorithm>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/multi_linestring.hpp>
#include <cmath>
#include <numbers>
#include <sstream>

namespace wcmps::scene {

namespace {
using Ring = Polygon::ring_type;
using Line = bg::model::linestring<Point>;
using Lines = bg::model::multi_linestring<Line>;

std::string at(const Point& p) {
    std::ostringstream os;
    os.precision(6);
    os << "(" << p.x() << ", " << p.y() << ")";
    return os.str();
}

Ring ring_of(const Points& pts) {
    Ring r;
    for (const auto& [x, y] : pts)
        r.emplace_back(x, y);
    if (!r.empty() && !bg::equals(r.front(), r.back())) r.push_back(r.front());
    return r;
}

/// The first point where two segments of the rings of `poly` cross or touch where they should
/// not (Boost's validity reports only that they do).
std::string crossing_of(const Polygon& poly) {
    std::vector<std::pair<Point, Point>> segs;
    const auto add = [&segs](const Ring& r) {
        for (std::size_t k = 0; k + 1 < r.size(); ++k)
            segs.emplace_back(r[k], r[k + 1]);
    };
    add(poly.outer());
    for (const Ring& h : poly.inners())
        add(h);
    for (std::size_t i = 0; i < segs.size(); ++i)
        for (std::size_t j = i + 2; j < segs.size(); ++j) {
            using Seg = bg::model::segment<Point>;
            const Seg a(segs[i].first, segs[i].second), b(segs[j].first, segs[j].second);
            std::vector<Point> hits;
            bg::intersection(a, b, hits);
            for (const Point& h : hits) {
                // Neighbours in a ring meet at their shared vertex: not a crossing.
                const bool shared = bg::equals(h, segs[i].first) || bg::equals(h, segs[i].second);
                if (!shared || !(bg::equals(h, segs[j].first) || bg::equals(h, segs[j].second)))
                    return " at " + at(h);
            }
        }
    return "";
}
}  // namespace

Region box_region(Real x0, Real x1, Real y0, Real y1) {
    Polygon p;
    p.outer() = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
    bg::correct(p);
    return Region{p};
}

Region polygon_region(const Points& outer, const std::vector<Points>& holes) {
    Polygon p;
    p.outer() = ring_of(outer);
    for (const Points& h : holes)
        p.inners().push_back(ring_of(h));
    const auto distinct = [](const Ring& r) {
        std::vector<std::pair<Real, Real>> v;
        for (const Point& q : r)
            v.emplace_back(q.x(), q.y());
        std::sort(v.begin(), v.end());
        return std::unique(v.begin(), v.end()) - v.begin();
    };
    if (distinct(p.outer()) < 3) throw GeometryError("has fewer than 3 distinct points");
    for (std::size_t k = 0; k < p.inners().size(); ++k)
        if (distinct(p.inners()[k]) < 3)
            throw GeometryError("hole " + std::to_string(k + 1) +
                                " has fewer than 3 distinct points");
    bg::correct(p);  // orientation and closure; validity is checked after it
    if (!(std::abs(bg::area(p.outer())) > 0)) {
        // Points on one line have no area; a figure of eight has none either, but crosses.
        const Point& a = p.outer()[0];
        bool line = true;
        for (const Point& q : p.outer())
            for (const Point& r : p.outer())
                line =
                    line && (q.x() - a.x()) * (r.y() - a.y()) == (q.y() - a.y()) * (r.x() - a.x());
        if (!line) throw GeometryError("crosses itself" + crossing_of(p));
        throw GeometryError("has zero area");
    }
    bg::validity_failure_type failure{};
    if (!bg::is_valid(p, failure)) {
        switch (failure) {
            case bg::failure_self_intersections:
                throw GeometryError("crosses itself" + crossing_of(p));
            case bg::failure_interior_rings_outside:
                throw GeometryError("has a hole outside its outer ring");
            case bg::failure_nested_interior_rings:
                throw GeometryError("has a hole inside another hole");
            case bg::failure_disconnected_interior:
                throw GeometryError("has holes that cut it in two");
            case bg::failure_spikes:
                throw GeometryError("has a spike (a point where the outline turns back on itself)");
            case bg::failure_wrong_topological_dimension:
            case bg::failure_few_points:
                throw GeometryError("has zero area");
            default: {
                std::string why;
                bg::is_valid(p, why);
                throw GeometryError("is not a valid polygon (" + why + ")");
            }
        }
    }
    return Region{p};
}

Region circle_region(Real cx, Real cy, Real r, Real tolerance) {
    if (!(r > 0)) throw GeometryError("has a radius that is not positive");
    // The regular n-gon inscribed in the circle departs from it by at most r (1 - cos(pi/n)):
    // n >= pi / acos(1 - tolerance / r) keeps that within the tolerance.
    const Real t = std::clamp(tolerance / r, Real(1e-9), Real(1));
    int n = static_cast<int>(std::ceil(std::numbers::pi / std::acos(1 - t)));
    n = std::clamp(n, 16, 4096);
    Points pts;
    for (int k = 0; k < n; ++k) {
        const Real a = 2 * std::numbers::pi * k / n;
        pts.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    }
    return polygon_region(pts, {});
}

Region closed_polyline_region(const Points& line, CloseSide side, Real level) {
    if (line.size() < 2) throw GeometryError("has fewer than 2 points");
    const bool along_x = side == CloseSide::Below || side == CloseSide::Above;
    const int a = along_x ? 0 : 1;  // the coordinate that must increase
    const int b = 1 - a;            // the coordinate closed to the level
    for (std::size_t k = 1; k < line.size(); ++k)
        if (!(line[k][a] > line[k - 1][a]))
            throw GeometryError(std::string("point ") + std::to_string(k + 1) +
                                " does not have a " + (along_x ? "larger x" : "larger y") +
                                " than the point before it " + "(a line closed " +
                                (along_x ? "below or above" : "to the left or right") +
                                " must be ordered along " + (along_x ? "x" : "y") + ")");
    const bool up = side == CloseSide::Below || side == CloseSide::Left;  // line above the level
    for (std::size_t k = 0; k < line.size(); ++k)
        if (up ? !(line[k][b] > level) : !(line[k][b] < level))
            throw GeometryError("point " + std::to_string(k + 1) + " lies " +
                                (up ? "at or below" : "at or above") +
                                " the level it is closed to (" + (along_x ? "y" : "x") + " = " +
                                std::to_string(level) + " m)");
    Points ring = line;
    std::array<Real, 2> end = line.back(), start = line.front();
    end[b] = level;
    start[b] = level;
    ring.push_back(end);
    ring.push_back(start);
    return polygon_region(ring, {});
}

Region transformed(const Region& r, Real degrees, Point pivot, Point shift) {
    const Real a = degrees * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a);
    Region out = r;
    bg::for_each_point(out, [&](Point& p) {
        const Real dx = p.x() - pivot.x(), dy = p.y() - pivot.y();
        p = Point(pivot.x() + c * dx - s * dy + shift.x(), pivot.y() + s * dx + c * dy + shift.y());
    });
    return out;
}

Region unite(const Region& a, const Region& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    Region out;
    bg::union_(a, b, out);
    return out;
}

Region subtract(const Region& a, const Region& b) {
    if (a.empty() || b.empty()) return a;
    Region out;
    bg::difference(a, b, out);
    return out;
}

Region intersection(const Region& a, const Region& b) {
    Region out;
    if (a.empty() || b.empty()) return out;
    bg::intersection(a, b, out);
    return out;
}

Real area(const Region& r) {
    return bg::area(r);
}

Point centroid(const Region& r) {
    Point c;
    bg::centroid(r, c);
    return c;
}

std::vector<std::pair<Real, Real>> row_intervals(const Region& r, Real y, Real x0, Real x1) {
    std::vector<std::pair<Real, Real>> out;
    if (r.empty() || !(x1 > x0)) return out;
    Line row{{x0, y}, {x1, y}};
    Lines parts;
    bg::intersection(row, r, parts);
    for (const Line& l : parts) {
        Real lo = x1, hi = x0;
        for (const Point& p : l) {
            lo = std::min(lo, p.x());
            hi = std::max(hi, p.x());
        }
        if (hi >= lo) out.emplace_back(lo, hi);
    }
    std::sort(out.begin(), out.end());
    std::vector<std::pair<Real, Real>> merged;
    for (const auto& iv : out) {
        if (!merged.empty() && iv.first <= merged.back().second)
            merged.back().second = std::max(merged.back().second, iv.second);
        else
            merged.push_back(iv);
    }
    return merged;
}

bool RowCover::covers(Point p) const {
    auto it = rows_.find(p.y());
    if (it == rows_.end()) it = rows_.emplace(p.y(), row_intervals(*r_, p.y(), x0_, x1_)).first;
    for (const auto& [lo, hi] : it->second)
        if (p.x() >= lo - eps_ && p.x() <= hi + eps_) return true;
    return false;
}

Point nearest_point(Point p, const Segment& s) {
    const Real dx = s.b.x() - s.a.x(), dy = s.b.y() - s.a.y();
    const Real len2 = dx * dx + dy * dy;
    Real t = len2 > 0 ? ((p.x() - s.a.x()) * dx + (p.y() - s.a.y()) * dy) / len2 : Real(0);
    t = std::clamp(t, Real(0), Real(1));
    return {s.a.x() + t * dx, s.a.y() + t * dy};
}

Real linf_distance(Point p, const Segment& s) {
    // f(t) = max(|ax + t dx - px|, |ay + t dy - py|) is convex and piecewise linear in t: its
    // minimum over [0, 1] lies at an end or at a kink, where one component vanishes or the two
    // are equal in magnitude.
    const Real ux = s.a.x() - p.x(), uy = s.a.y() - p.y();
    const Real dx = s.b.x() - s.a.x(), dy = s.b.y() - s.a.y();
    const auto f = [&](Real t) { return std::max(std::abs(ux + t * dx), std::abs(uy + t * dy)); };
    Real best = std::min(f(0), f(1));
    const auto try_t = [&](Real num, Real den) {
        if (den != 0) {
            const Real t = num / den;
            if (t > 0 && t < 1) best = std::min(best, f(t));
        }
    };
    try_t(-ux, dx);
    try_t(-uy, dy);
    try_t(uy - ux, dx - dy);   // ux + t dx = uy + t dy
    try_t(-uy - ux, dx + dy);  // ux + t dx = -(uy + t dy)
    return best;
}

std::vector<Segment> boundary_segments(const Region& r) {
    std::vector<Segment> out;
    const auto add = [&out](const Ring& ring) {
        for (std::size_t k = 0; k + 1 < ring.size(); ++k)
            if (!bg::equals(ring[k], ring[k + 1])) out.push_back({ring[k], ring[k + 1]});
    };
    for (const Polygon& p : r) {
        add(p.outer());
        for (const Ring& h : p.inners())
            add(h);
    }
    return out;
}

}  // namespace wcmps::scene
