// SPDX-License-Identifier: MIT
#include "engine/scene/walls.hpp"

#include "engine/stop.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace wcmps::scene {

namespace {
namespace bgi = boost::geometry::index;
using Box = bg::model::box<Point>;
using SegmentTree = bgi::rtree<std::pair<Box, std::size_t>, bgi::quadratic<16>>;

Box box_of(const Segment& s) {
    return {Point(std::min(s.a.x(), s.b.x()), std::min(s.a.y(), s.b.y())),
            Point(std::max(s.a.x(), s.b.x()), std::max(s.a.y(), s.b.y()))};
}

/// The tank's nodes in the order of the walls before scenes: the floor layer by layer (the
/// corner blocks below the side walls included), then the side walls row by row; the floor and
/// the left wall on the lattice of the origin, the right wall on that of its face x = L.
std::vector<Point> tank_nodes(const SceneFrame& f, int layers) {
    const Real l0 = f.l0, L = f.length;
    std::vector<Real> xs;
    for (int k = layers; k >= 1; --k)
        xs.push_back(-(k - Real(0.5)) * l0);
    for (Index i = 0;; ++i) {
        const Real x = (i + Real(0.5)) * l0;
        if (x >= L) break;
        xs.push_back(x);
    }
    if (f.right_wall)
        for (int k = 1; k <= layers; ++k)
            xs.push_back(L + (k - Real(0.5)) * l0);
    std::vector<Point> out;
    for (int k = 1; k <= layers; ++k)
        for (const Real x : xs)
            out.emplace_back(x, -(k - Real(0.5)) * l0);
    const auto rows = static_cast<Index>(std::llround(f.top / l0));
    for (Index j = 0; j < rows; ++j) {
        const Real y = (j + Real(0.5)) * l0;
        for (int k = 1; k <= layers; ++k) {
            out.emplace_back(-(k - Real(0.5)) * l0, y);
            if (f.right_wall) out.emplace_back(L + (k - Real(0.5)) * l0, y);
        }
    }
    return out;
}

/// The nodes of body b's lattice inside the box [x0, x1] x [y0, y1], row by row.
std::vector<Point> lattice_nodes(const Body& b, Real x0, Real x1, Real y0, Real y1, Real l0) {
    std::vector<Point> out;
    const auto lo = [&](Real v, Real o) {
        return static_cast<long long>(std::floor((v - o) / l0));
    };
    const auto hi = [&](Real v, Real o) { return static_cast<long long>(std::ceil((v - o) / l0)); };
    const Real ox = b.origin.x(), oy = b.origin.y();
    for (long long j = lo(y0, oy) - 1; j <= hi(y1, oy); ++j) {
        const Real y = oy + (static_cast<Real>(j) + Real(0.5)) * l0;
        if (y < y0 || y > y1) continue;
        for (long long i = lo(x0, ox) - 1; i <= hi(x1, ox); ++i) {
            const Real x = ox + (static_cast<Real>(i) + Real(0.5)) * l0;
            if (x >= x0 && x <= x1) out.emplace_back(x, y);
        }
    }
    return out;
}

/// The unit vector along (dx, dy), exact for the directions of a lattice: an axis (the other
/// component below 1e-12 of the length) or a diagonal (the two equal in magnitude within that).
Point unit(Real dx, Real dy) {
    const Real len = std::hypot(dx, dy);
    const Real tol = 1e-12 * len;
    if (std::abs(dy) <= tol) return {dx > 0 ? Real(1) : Real(-1), 0};
    if (std::abs(dx) <= tol) return {0, dy > 0 ? Real(1) : Real(-1)};
    if (std::abs(std::abs(dx) - std::abs(dy)) <= tol) {
        const Real r2 = std::sqrt(Real(0.5));
        return {dx > 0 ? r2 : -r2, dy > 0 ? r2 : -r2};
    }
    return {dx / len, dy / len};
}

/// Accepted nodes on a hash grid of cell l0, to keep nodes of two lattices apart.
class NodeGrid {
  public:
    explicit NodeGrid(Real l0) : l0_(l0) {}
    bool near(Real x, Real y, Real gap) const {
        const long long cx = cell(x), cy = cell(y);
        for (long long a = -1; a <= 1; ++a)
            for (long long b = -1; b <= 1; ++b) {
                const auto it = cells_.find(key(cx + a, cy + b));
                if (it == cells_.end()) continue;
                for (const Point& p : it->second)
                    if (std::hypot(p.x() - x, p.y() - y) < gap) return true;
            }
        return false;
    }
    void add(Real x, Real y) { cells_[key(cell(x), cell(y))].emplace_back(x, y); }

  private:
    long long cell(Real v) const { return static_cast<long long>(std::floor(v / l0_)); }
    static long long key(long long cx, long long cy) { return cx * 4000037LL + cy; }
    Real l0_;
    std::unordered_map<long long, std::vector<Point>> cells_;
};

/// Classifies candidate nodes against a set of wetted segments.
class Classifier {
  public:
    Classifier(const std::vector<WetSegment>& wet, std::vector<std::size_t> use, Real l0,
               int layers)
        : wet_(wet), l0_(l0), depth_(layers * l0), layers_(layers) {
        for (const std::size_t k : use)
            tree_.insert({box_of(wet[k].s), k});
    }

    /// The node at p, or false where it lies deeper than the band.
    bool classify(Point p, WallNode& n) const {
        std::vector<std::pair<Box, std::size_t>> hits;
        tree_.query(bgi::intersects(Box(Point(p.x() - depth_, p.y() - depth_),
                                        Point(p.x() + depth_, p.y() + depth_))),
                    std::back_inserter(hits));
        Real dinf = 1e300, d2 = 1e300;
        std::size_t nearest = 0;
        for (const auto& [box, k] : hits) {
            const Segment& s = wet_[k].s;
            dinf = std::min(dinf, linf_distance(p, s));
            const Point c = nearest_point(p, s);
            const Real e = (c.x() - p.x()) * (c.x() - p.x()) + (c.y() - p.y()) * (c.y() - p.y());
            // Ties (a node equidistant from two pieces) go to the lower body, then the first.
            if (e < d2 || (e == d2 && wet_[k].body < wet_[nearest].body)) {
                d2 = e;
                nearest = k;
            }
        }
        const auto layer = static_cast<long long>(std::floor(dinf / l0_)) + 1;
        if (hits.empty() || layer > layers_) return false;
        n.x = p.x();
        n.y = p.y();
        n.body = wet_[nearest].body;
        n.wall = layer == 1;
        n.nx = n.ny = 0;
        if (n.wall) {
            // The direction from the nearest wetted point to the node; where pieces of the
            // node's body are equally near (a convex corner of the solid, whose two faces lie
            // at the same distance), the mean of their directions.
            const Real tie = d2 + 1e-12 * l0_ * l0_;
            Real sx = 0, sy = 0;
            for (const auto& [box, k] : hits) {
                if (wet_[k].body != n.body) continue;
                const Segment& s = wet_[k].s;
                const Point c = nearest_point(p, s);
                Real dx = p.x() - c.x(), dy = p.y() - c.y();
                if (dx * dx + dy * dy > tie) continue;
                // On the segment itself: its inward normal (the solid is on its left).
                if (dx * dx + dy * dy <= 1e-24 * l0_ * l0_) {
                    dx = -(s.b.y() - s.a.y());
                    dy = s.b.x() - s.a.x();
                }
                const Point u = unit(dx, dy);
                sx += u.x();
                sy += u.y();
            }
            const Point u = unit(sx, sy);
            n.nx = u.x();
            n.ny = u.y();
        }
        return true;
    }

  private:
    const std::vector<WetSegment>& wet_;
    SegmentTree tree_;
    Real l0_, depth_;
    int layers_;
};

}  // namespace

std::vector<WallNode> wall_nodes(const std::vector<Body>& bodies,
                                 const std::vector<WetSegment>& wet, const SceneFrame& f,
                                 int layers) {
    const Real l0 = f.l0, T = layers * l0, gap = kMinWallGap * l0;
    const Real eps = 1e-9 * l0;
    NodeGrid grid(l0);
    // The moving bodies first (their nodes keep their places; a node at rest too close to one
    // gives way), each against its own outline.
    std::vector<WallNode> moving;
    for (const Body& b : bodies) {
        if (!b.moving) continue;
        std::vector<std::size_t> own;
        for (std::size_t k = 0; k < wet.size(); ++k)
            if (wet[k].body == b.id) own.push_back(k);
        const Classifier cls(wet, own, l0, layers);
        Box bb;
        bg::envelope(b.region, bb);
        for (const Point& p : lattice_nodes(b, bb.min_corner().x(), bb.max_corner().x(),
                                            bb.min_corner().y(), bb.max_corner().y(), l0)) {
            WallNode n;
            if (!bg::covered_by(p, b.region) || !cls.classify(p, n)) continue;
            n.body = b.id;
            moving.push_back(n);
            grid.add(n.x, n.y);
        }
    }
    // The bodies at rest share their union's wetted boundary.
    std::vector<std::size_t> rest;
    for (std::size_t k = 0; k < wet.size(); ++k) {
        const auto it = std::find_if(bodies.begin(), bodies.end(),
                                     [&](const Body& b) { return b.id == wet[k].body; });
        if (it != bodies.end() && !it->moving) rest.push_back(k);
    }
    const Classifier cls(wet, rest, l0, layers);
    const Region solid = fixed_union(bodies);
    RowCover cover(solid, -T - l0, f.length + T + l0, eps);
    std::vector<WallNode> out;
    const auto take = [&](const std::vector<Point>& candidates) {
        for (const Point& p : candidates) {
            WallNode n;
            if (grid.near(p.x(), p.y(), gap) || !cover.covers(p) || !cls.classify(p, n)) continue;
            out.push_back(n);
            grid.add(n.x, n.y);
        }
    };
    take(tank_nodes(f, layers));
    for (const Body& b : bodies) {
        if (b.moving || b.id == kTankBody) continue;
        poll_stop("the set-up (walls)");
        Box bb;
        bg::envelope(b.region, bb);
        take(lattice_nodes(b, std::max(bb.min_corner().x(), -T),
                           std::min(bb.max_corner().x(), f.length + T),
                           std::max(bb.min_corner().y(), -T), bb.max_corner().y(), l0));
    }
    out.insert(out.end(), moving.begin(), moving.end());
    return out;
}

void share_faces(std::vector<WallNode>& nodes, const std::vector<WetSegment>& wet, Real l0) {
    // The wall-layer nodes of each body on a hash grid of cell 2 l0: a wetted point's nearest
    // wall-layer node of its body lies within sqrt 2 l0 (method.md §7.2), so within its 3 x 3
    // cells.
    const Real cell = 2 * l0;
    const auto key = [cell](Real x, Real y, std::int32_t body) {
        const auto cx = static_cast<long long>(std::floor(x / cell));
        const auto cy = static_cast<long long>(std::floor(y / cell));
        return (cx * 4000037LL + cy) * 64 + body;
    };
    std::unordered_map<long long, std::vector<std::size_t>> grid;
    for (std::size_t k = 0; k < nodes.size(); ++k)
        if (nodes[k].wall) grid[key(nodes[k].x, nodes[k].y, nodes[k].body)].push_back(k);
    const Real step = l0 / 16;
    for (const WetSegment& w : wet) {
        const Real len = std::hypot(w.s.b.x() - w.s.a.x(), w.s.b.y() - w.s.a.y());
        const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
        const Real ds = len / n;
        for (int k = 0; k < n; ++k) {
            const Real t = (k + Real(0.5)) / n;
            const Real px = w.s.a.x() + t * (w.s.b.x() - w.s.a.x());
            const Real py = w.s.a.y() + t * (w.s.b.y() - w.s.a.y());
            std::size_t best = nodes.size();
            Real d2 = 1e300;
            for (int a = -1; a <= 1; ++a)
                for (int b = -1; b <= 1; ++b) {
                    const auto it = grid.find(key(px + a * cell, py + b * cell, w.body));
                    if (it == grid.end()) continue;
                    for (const std::size_t j : it->second) {
                        const Real e = (nodes[j].x - px) * (nodes[j].x - px) +
                                       (nodes[j].y - py) * (nodes[j].y - py);
                        if (e < d2) {
                            d2 = e;
                            best = j;
                        }
                    }
                }
            if (best < nodes.size()) nodes[best].face_length += ds;
        }
    }
    // The face point: the nearest point of the body's wetted outline (within the band's
    // diagonal, sqrt 2 l0 x the depth of the wall layer).
    SegmentTree tree;
    for (std::size_t k = 0; k < wet.size(); ++k)
        tree.insert({box_of(wet[k].s), k});
    for (WallNode& n : nodes) {
        if (!n.wall) continue;
        Real d2 = 1e300;
        std::vector<std::pair<Box, std::size_t>> hits;
        tree.query(bgi::intersects(
                       Box(Point(n.x - 2 * l0, n.y - 2 * l0), Point(n.x + 2 * l0, n.y + 2 * l0))),
                   std::back_inserter(hits));
        for (const auto& [box, k] : hits) {
            const WetSegment& w = wet[k];
            if (w.body != n.body) continue;
            const Point q = nearest_point(Point(n.x, n.y), w.s);
            const Real e = (q.x() - n.x) * (q.x() - n.x) + (q.y() - n.y) * (q.y() - n.y);
            if (e < d2) {
                d2 = e;
                n.face_dx = q.x() - n.x;
                n.face_dy = q.y() - n.y;
            }
        }
    }
}

}  // namespace wcmps::scene
