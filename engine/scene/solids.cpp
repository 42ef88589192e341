// SPDX-License-Identifier: MIT
#include "engine/scene/solids.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::scene {

namespace {
namespace bgi = boost::geometry::index;
using Box = bg::model::box<Point>;

CloseSide side_of(SolidSide s) {
    switch (s) {
        case SolidSide::Below:
            return CloseSide::Below;
        case SolidSide::Above:
            return CloseSide::Above;
        case SolidSide::Left:
            return CloseSide::Left;
        case SolidSide::Right:
            return CloseSide::Right;
    }
    return CloseSide::Below;
}

/// The level a line closed to `s` is closed to: the outer faces of the tank's wall band.
Real level_of(SolidSide s, const SceneFrame& f) {
    switch (s) {
        case SolidSide::Below:
            return -f.wall;
        case SolidSide::Above:
            return f.top + f.wall;
        case SolidSide::Left:
            return -f.wall;
        case SolidSide::Right:
            return f.length + f.wall;
    }
    return -f.wall;
}

/// The shape of a solid as drawn, before rotation, shift and combination.
Region drawn_shape(const SolidConfig& s, const SceneFrame& f) {
    switch (s.shape) {
        case SolidShape::Box:
            return box_region(s.x_min, s.x_max, s.y_min, s.y_max);
        case SolidShape::Polygon:
            return polygon_region(s.points, s.holes);
        case SolidShape::Circle:
            return circle_region(s.centre[0], s.centre[1], s.radius, f.l0 / 100);
        case SolidShape::Polyline:
        case SolidShape::Profile:
            return closed_polyline_region(s.points, side_of(s.close), level_of(s.close, f));
    }
    return {};
}

/// The key a problem with the drawn shape of `s` is reported at.
std::string shape_key(const SolidConfig& s) {
    const std::string k = "solids." + s.name + ".";
    switch (s.shape) {
        case SolidShape::Box:
            return k + "x_max";
        case SolidShape::Circle:
            return k + "radius";
        case SolidShape::Profile:
            return k + "file";
        default:
            return k + "points";
    }
}

std::size_t index_of(const std::vector<SolidConfig>& solids, const std::string& name) {
    for (std::size_t k = 0; k < solids.size(); ++k)
        if (solids[k].name == name) return k;
    return solids.size();
}

Region region_of(const std::vector<SolidConfig>& solids, std::size_t k, const SceneFrame& f,
                 std::vector<std::size_t>& path) {
    const SolidConfig& s = solids[k];
    path.push_back(k);
    Region r;
    try {
        r = drawn_shape(s, f);
    } catch (const GeometryError& e) {
        throw GeometryError(shape_key(s) + ": the " + std::string(name_of(kSolidShapes, s.shape)) +
                            " " + e.what());
    }
    if (s.rotate != 0 || s.offset[0] != 0 || s.offset[1] != 0) {
        const Point pivot = s.pivot ? Point((*s.pivot)[0], (*s.pivot)[1]) : centroid(r);
        r = transformed(r, s.rotate, pivot, Point(s.offset[0], s.offset[1]));
    }
    for (const bool adding : {true, false}) {
        const std::string key = "solids." + s.name + (adding ? ".add" : ".subtract");
        for (const std::string& name : adding ? s.add : s.subtract) {
            const std::size_t j = index_of(solids, name);
            if (j == solids.size())
                throw GeometryError(key + ": there is no solid '" + name + "' ([solids." + name +
                                    "])");
            if (std::find(path.begin(), path.end(), j) != path.end())
                throw GeometryError(key + ": '" + name + "' contains " + s.name +
                                    " itself (the parts of a solid may not be circular)");
            const Region other = region_of(solids, j, f, path);
            r = adding ? unite(r, other) : subtract(r, other);
        }
    }
    path.pop_back();
    return r;
}
}  // namespace

SceneFrame scene_frame(const CaseConfig& c, Real length, int layers) {
    SceneFrame f;
    f.l0 = c.spacing;
    f.length = length;
    f.top = static_cast<Real>(std::llround(c.tank.height / c.spacing)) * c.spacing;
    f.wall = layers * c.spacing;
    f.right_wall = c.tank.right == EndKind::Wall;
    return f;
}

Region solid_region(const std::vector<SolidConfig>& solids, std::size_t k, const SceneFrame& f) {
    std::vector<std::size_t> path;
    Region r = region_of(solids, k, f, path);
    if (!(area(r) > 0))
        throw GeometryError("solids." + solids[k].name +
                            ": nothing is left of it (zero area after its subtract)");
    return r;
}

bool is_part(const std::vector<SolidConfig>& solids, std::size_t k) {
    for (const SolidConfig& s : solids)
        for (const auto* names : {&s.add, &s.subtract})
            if (std::find(names->begin(), names->end(), solids[k].name) != names->end())
                return true;
    return false;
}

std::vector<Body> scene_bodies(const CaseConfig& c, const SceneFrame& f) {
    std::vector<Body> bodies;
    // The tank: its floor and side walls, the band of the wall layers around the inner box
    // [0, L] x [0, top] (no right wall for an outflow), up to the top of the side walls.
    const Real x1 = f.right_wall ? f.length + f.wall : f.length;
    bodies.push_back(
        {"tank", kTankBody,
         subtract(box_region(-f.wall, x1, -f.wall, f.top), box_region(0, f.length, 0, f.top)),
         false, Point(0, 0)});
    if (c.gate.enabled) {
        // The gate: a plate of the wall band's thickness from the floor, on its own lattice
        // (its upstream face at gate.x): it moves.
        const Real h = static_cast<Real>(std::llround(c.gate.height / c.spacing)) * c.spacing;
        bodies.push_back({"gate", kGateBody, box_region(c.gate.x, c.gate.x + f.wall, 0, h), true,
                          Point(c.gate.x, 0)});
    }
    std::int32_t id = kFirstSolidBody;
    for (std::size_t k = 0; k < c.solids.size(); ++k)
        if (!is_part(c.solids, k))
            bodies.push_back(
                {c.solids[k].name, id++, solid_region(c.solids, k, f), false, Point(0, 0)});
    return bodies;
}

Real bed_height(const Region& solid, Real x, const SceneFrame& f) {
    // The columns of the region as rows of the region turned by -90 degrees: x' = y, y' = -x.
    const Region turned = transformed(solid, -90, Point(0, 0), Point(0, 0));
    for (const auto& [lo, hi] : row_intervals(turned, -x, -f.wall - f.l0, f.top + f.wall + f.l0))
        if (lo <= -0.5 * f.l0 && hi >= 0) return hi;  // the interval that holds the floor
    return 0;
}

Region fixed_union(const std::vector<Body>& bodies) {
    Region u;
    for (const Body& b : bodies)
        if (!b.moving) u = unite(u, b.region);
    return u;
}

namespace {
/// Whether the point lies in the tank's inner box [0, L] x [0, inf), within eps (the faces it
/// must tell apart, the outer faces and the tops of the side walls, lie a wall band away).
bool in_tank(const Point& p, const SceneFrame& f, Real eps) {
    return p.x() >= -eps && p.x() <= f.length + eps && p.y() >= -eps;
}

/// The pieces of `s` between the vertices of `vertices` that lie on it (within eps).
std::vector<Segment> split_at(const Segment& s,
                              const bgi::rtree<Point, bgi::quadratic<16>>& vertices, Real eps) {
    Box b(Point(std::min(s.a.x(), s.b.x()) - eps, std::min(s.a.y(), s.b.y()) - eps),
          Point(std::max(s.a.x(), s.b.x()) + eps, std::max(s.a.y(), s.b.y()) + eps));
    std::vector<Point> near;
    vertices.query(bgi::intersects(b), std::back_inserter(near));
    const Real dx = s.b.x() - s.a.x(), dy = s.b.y() - s.a.y(), len2 = dx * dx + dy * dy;
    std::vector<Real> ts;
    for (const Point& v : near) {
        const Point q = nearest_point(v, s);
        if (bg::distance(q, v) > eps) continue;
        const Real t = ((v.x() - s.a.x()) * dx + (v.y() - s.a.y()) * dy) / len2;
        if (t * std::sqrt(len2) > eps && (1 - t) * std::sqrt(len2) > eps) ts.push_back(t);
    }
    std::sort(ts.begin(), ts.end());
    std::vector<Segment> out;
    Point from = s.a;
    for (const Real t : ts) {
        const Point to(s.a.x() + t * dx, s.a.y() + t * dy);
        out.push_back({from, to});
        from = to;
    }
    out.push_back({from, s.b});
    return out;
}
}  // namespace

std::vector<WetSegment> wetted_boundary(const std::vector<Body>& bodies, const SceneFrame& f) {
    const Real eps = 1e-9 * (f.length + f.top + f.wall + 1);
    // Every vertex of the bodies at rest, and their outline segments with their body.
    bgi::rtree<Point, bgi::quadratic<16>> vertices;
    std::vector<std::pair<Segment, std::int32_t>> outlines;
    for (const Body& b : bodies) {
        if (b.moving) continue;
        for (const Segment& s : boundary_segments(b.region)) {
            vertices.insert(s.a);
            outlines.emplace_back(s, b.id);
        }
    }
    bgi::rtree<std::pair<Box, std::size_t>, bgi::quadratic<16>> owners;
    for (std::size_t k = 0; k < outlines.size(); ++k) {
        const Segment& s = outlines[k].first;
        owners.insert({Box(Point(std::min(s.a.x(), s.b.x()), std::min(s.a.y(), s.b.y())),
                           Point(std::max(s.a.x(), s.b.x()), std::max(s.a.y(), s.b.y()))),
                       k});
    }
    std::vector<WetSegment> out;
    for (const Segment& s : boundary_segments(fixed_union(bodies)))
        for (const Segment& piece : split_at(s, vertices, eps)) {
            const Point m((piece.a.x() + piece.b.x()) / 2, (piece.a.y() + piece.b.y()) / 2);
            if (!in_tank(m, f, 0.01 * f.l0)) continue;
            // The body whose outline the piece lies on (the lowest id); the nearest outline
            // if round-off in the union moved it by more than eps.
            std::vector<std::pair<Box, std::size_t>> hits;
            owners.query(bgi::intersects(Box(Point(m.x() - 1e3 * eps, m.y() - 1e3 * eps),
                                             Point(m.x() + 1e3 * eps, m.y() + 1e3 * eps))),
                         std::back_inserter(hits));
            std::int32_t body = -1;
            Real best = 1e300;
            for (const auto& [box, k] : hits) {
                const Real d = bg::distance(m, nearest_point(m, outlines[k].first));
                const std::int32_t id = outlines[k].second;
                if (d < best - eps || (d <= best + eps && id < body)) {
                    best = std::min(best, d);
                    body = id;
                }
            }
            if (body < 0) body = kTankBody;  // unreachable: the union's outline is the bodies'
            out.push_back({piece, body});
        }
    for (const Body& b : bodies)
        if (b.moving)
            for (const Segment& s : boundary_segments(b.region)) {
                const Point m((s.a.x() + s.b.x()) / 2, (s.a.y() + s.b.y()) / 2);
                if (in_tank(m, f, 0.01 * f.l0)) out.push_back({s, b.id});
            }
    return out;
}

}  // namespace wcmps::scene
