// SPDX-License-Identifier: MIT
/// \file
/// \brief Regions of the plane for scenes, on Boost.Geometry: the shapes a case draws (boxes,
/// polygons with holes, circles, polylines closed to a level), their validity, rotation and
/// shift, union and difference, and the two distances the walls are built with (docs/method.md
/// §7). Coordinates in metres.
#pragma once

#include "engine/core/types.hpp"

// GCC 12 at -O3 reports the bounding-box helper of Boost 1.74's envelope and R-tree
// (boost/geometry/algorithms/detail/expand/indexed.hpp) as maybe uninitialised: it is set by its
// first expansion. The warning is silenced for Boost's own lines only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/index/rtree.hpp>
#pragma GCC diagnostic pop

#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace wcmps::scene {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<Real>;
/// Counter-clockwise outer rings, clockwise holes, closed (first point repeated).
using Polygon = bg::model::polygon<Point, false, true>;
/// A region: any number of polygons, each with holes.
using Region = bg::model::multi_polygon<Polygon>;
/// Points as a case writes them, [x, y] [m].
using Points = std::vector<std::array<Real, 2>>;

/// A shape that is not a region (what is wrong, in words a message can quote).
struct GeometryError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The box [x0, x1] x [y0, y1].
Region box_region(Real x0, Real x1, Real y0, Real y1);

/// The polygon with outer ring `outer` and the given holes (either orientation, closed or
/// not). Throws GeometryError for fewer than 3 distinct points, zero area, a ring that crosses
/// itself or another, a hole outside the outer ring.
Region polygon_region(const Points& outer, const std::vector<Points>& holes);

/// A circle of centre (cx, cy) and radius r as the regular polygon whose edges depart from the
/// circle by at most `tolerance` [m] (at least 16 edges).
Region circle_region(Real cx, Real cy, Real r, Real tolerance);

/// Where an open polyline is closed to make a region: the solid lies below (a bed), above (a
/// ceiling), left or right (a wall profile) of the line.
enum class CloseSide { Below, Above, Left, Right };

/// The region between the open polyline `line` and the level `level` (a y for below and above,
/// an x for left and right): the line, then perpendiculars from its ends to the level. The line
/// must be monotonic along the level (x strictly increasing for below and above, y for left and
/// right) and stay on its side of the level; GeometryError says where it does not.
Region closed_polyline_region(const Points& line, CloseSide side, Real level);

/// `r` rotated by `degrees` (counter-clockwise) about `pivot`, then shifted by `shift`.
Region transformed(const Region& r, Real degrees, Point pivot, Point shift);

Region unite(const Region& a, const Region& b);
Region subtract(const Region& a, const Region& b);
Region intersection(const Region& a, const Region& b);
Real area(const Region& r);
/// Centroid of a region of non-zero area.
Point centroid(const Region& r);

/// The closed x-intervals where the horizontal line at height y meets the region, sorted and
/// merged, within [x0, x1].
std::vector<std::pair<Real, Real>> row_intervals(const Region& r, Real y, Real x0, Real x1);

/// Whether points lie in a region (its boundary included, within eps), from the intervals of
/// their rows (row_intervals()), cached by height: one intersection per row for the many points
/// of a lattice row.
class RowCover {
  public:
    RowCover(const Region& r, Real x0, Real x1, Real eps) : r_(&r), x0_(x0), x1_(x1), eps_(eps) {}
    bool covers(Point p) const;

  private:
    const Region* r_;
    Real x0_, x1_, eps_;
    mutable std::map<Real, std::vector<std::pair<Real, Real>>> rows_;
};

/// A straight piece of a boundary, from a to b, with the solid on its left (a ring of a Region
/// walked in its own direction: counter-clockwise outer rings and clockwise holes both have the
/// solid on their left), so (-(b - a).y, (b - a).x) points into the solid.
struct Segment {
    Point a, b;
};

/// Euclidean nearest point of the segment to p.
Point nearest_point(Point p, const Segment& s);

/// Distance from p to the segment in the maximum norm, max(|dx|, |dy|) minimised along it [m].
Real linf_distance(Point p, const Segment& s);

/// Every segment of the region's rings, oriented with the solid on the left.
std::vector<Segment> boundary_segments(const Region& r);

}  // namespace wcmps::scene
