// SPDX-License-Identifier: MIT
// The water bodies of a resolved case beyond their keys (engine/case/scene_keys.cpp reads those):
// a polygon's outline, a fill's region (everything connected to its seed below its level, found
// once the solids are drawn), and the checks of extent, the tallest column and overlaps.
#include "engine/case/loader_internal.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/solids.hpp"
#include "engine/scene/water.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::case_detail {

namespace {

/// The smallest water block and tallest column, in particle layers (check_extent(): why).
constexpr long long kMinBlockLayers = 4;
constexpr long long kMinColumnLayers = 8;

/// The keys a problem with the extent of body `b` is reported at.
std::vector<std::string> extent_keys(const WaterBlock& b, bool across) {
    const std::string key = "water." + b.name;
    switch (b.shape) {
        case WaterShape::Box:
            return across ? std::vector<std::string>{key + ".x_max", key + ".x_min"}
                          : std::vector<std::string>{key + ".y_max", key + ".y_min"};
        case WaterShape::Polygon:
            return {key + ".points"};
        case WaterShape::Fill:
            return {key + ".level", key + ".seed"};
    }
    return {key};
}

}  // namespace

/// A body of `layers` lattice points across (or up) has fewer than kMinBlockLayers: refused
/// naming `keys`. The scene gives a box round(extent / l0) lattice columns and rows. Below a free
/// surface the number density of the two outer layers falls short of beta n0 (at re = 4 l0 on
/// the lattice: 0.63 n0 and 0.91 n0, then 0.99 n0), so they are free-surface particles with
/// p = 0, and only from the fourth layer (re/l0) on has a particle the full kernel support. A
/// block of fewer layers is all surface: no pressure, no interior (a film of 2 layers slides as
/// loose particles).
void check_extent(const Origins& o, const CaseConfig& c, const WaterBlock& b, bool across) {
    const Real l0 = c.spacing;
    const Real extent = across ? b.x_max - b.x_min : b.y_max - b.y_min;
    const long long layers = std::llround(extent / l0);
    if (layers >= kMinBlockLayers) return;
    auto named = extent_keys(b, across);
    named.push_back("particles.spacing");
    fail(o, named,
         "is " + std::to_string(layers) + " particle spacings " + (across ? "wide" : "high") +
             " (" + fmt_number(extent) + " m at particles.spacing = " + fmt_number(l0) +
             " m); a water block needs at least 4 in x and in y, the kernel radius "
             "re = 4 l0: below a free surface the two outer layers are free-surface "
             "particles (n* < beta n0, p = 0), so a thinner block has no layer with "
             "the full kernel support. Use particles.spacing <= " +
             fmt_floor(extent / (kMinBlockLayers - 0.5)) + " m",
         "water." + b.name);
}

namespace {

/// The keys naming the tallest column's height.
std::vector<std::string> tallest_keys(const WaterBlock& b) {
    auto keys = extent_keys(b, false);
    keys.push_back("particles.spacing");
    return keys;
}

/// The region of a box, polygon or fill body (the last two as the loader drew them).
scene::Region region_of(const WaterBlock& b) {
    if (b.shape == WaterShape::Box) return scene::box_region(b.x_min, b.x_max, b.y_min, b.y_max);
    return scene::water_region(b);
}

/// The tallest column drives the flow (its height H sets the dam-break speed 2 sqrt(g H) and
/// c0): at 8 layers (2 re) 5 of them have the full kernel support below the two free-surface
/// layers and carry its hydrostatic pressure; a column of a handful of particles has no
/// interior and its collapse is a heap of surface particles.
void check_tallest(const Origins& o, const CaseConfig& c) {
    const WaterBlock* tallest = &c.water.front();
    for (const WaterBlock& b : c.water)
        if (b.y_max - b.y_min > tallest->y_max - tallest->y_min) tallest = &b;
    const Real h = tallest->y_max - tallest->y_min, l0 = c.spacing;
    const long long layers = std::llround(h / l0);
    const std::string key = "water." + tallest->name;
    if (layers < kMinColumnLayers)
        fail(o, tallest_keys(*tallest),
             "is the tallest water column, " + std::to_string(layers) +
                 " particle spacings high (" + fmt_number(h) +
                 " m at particles.spacing = " + fmt_number(l0) +
                 " m); the tallest column needs at least 8, twice the kernel radius re = "
                 "4 l0, so that most of it lies below its two free-surface layers with the "
                 "full kernel support and carries its hydrostatic pressure. Use "
                 "particles.spacing <= " +
                 fmt_floor(h / (kMinColumnLayers - 0.5)) + " m",
             key);
}

/// Blocks may touch but not overlap (issue 22). The scene gives each block its own lattice,
/// compressed for its own depth (particles.hydrostatic), and skips the points of a block that
/// fall inside one whose name sorts before it (TOML tables are read in name order): in an
/// overlap the rows of the two lattices meet at a seam 0.5 to 1.5 l0 apart, the hydrostatic
/// start is that of the wrong depth, and a layer drawn under the reservoir is not read as the
/// downstream layer of the shallow-water reference (which starts at the dam). Touching blocks
/// (cases/janosi_2004: reservoir and downstream layer at x = 0.38 m) are the way to build such
/// scenes.
void check_overlaps(const Origins& o, const CaseConfig& c) {
    for (std::size_t i = 0; i < c.water.size(); ++i)
        for (std::size_t j = i + 1; j < c.water.size(); ++j) {
            const WaterBlock& a = c.water[i];
            const WaterBlock& b = c.water[j];
            if (a.shape != WaterShape::Box || b.shape != WaterShape::Box) {
                const Real shared = scene::area(scene::intersection(region_of(a), region_of(b)));
                if (shared > 1e-6 * c.spacing * c.spacing)
                    fail(o, {"water." + b.name, "water." + a.name},
                         "overlaps water." + a.name + " (" + fmt_number(shared) +
                             " m^2 in common); water bodies may touch but not overlap");
                continue;
            }
            const Real x0 = std::max(a.x_min, b.x_min), x1 = std::min(a.x_max, b.x_max);
            const Real y0 = std::max(a.y_min, b.y_min), y1 = std::min(a.y_max, b.y_max);
            const Real tol = 1e-6 * c.spacing;  // shared edges written as the same number agree
            if (x1 - x0 > tol && y1 - y0 > tol)
                fail(o, {"water." + b.name, "water." + a.name},
                     "overlaps water." + a.name + " on x = " + fmt_number(x0) + ".." +
                         fmt_number(x1) + " m, y = " + fmt_number(y0) + ".." + fmt_number(y1) +
                         " m; water blocks may touch but not overlap (each is built on its own "
                         "lattice, compressed for its own depth): let them share an edge, e.g. "
                         "a downstream layer starting at the x_max of the reservoir");
        }
}

/// The bounding box of the body's region.
void set_bounds(WaterBlock& b) {
    scene::bg::model::box<scene::Point> box;
    scene::bg::envelope(scene::water_region(b), box);
    b.x_min = box.min_corner().x();
    b.x_max = box.max_corner().x();
    b.y_min = box.min_corner().y();
    b.y_max = box.max_corner().y();
}

/// The fill's region: the part of the tank below its level connected to its seed, around every
/// body (method.md §7.3).
void fill_water(WaterBlock& b, const Origins& o, const CaseConfig& c,
                const std::vector<scene::Body>& bodies, const scene::SceneFrame& f) {
    const std::string key = "water." + b.name;
    try {
        b.region = scene::rings_of(scene::fill_region(bodies, f, b.seed, b.level));
    } catch (const scene::GeometryError& e) {
        fail(o, {key + ".seed", key + ".level"}, e.what());
    }
    set_bounds(b);
    if (c.tank.right == EndKind::Outflow && b.x_max >= f.length - 1e-9 * f.length)
        fail(o, {key + ".seed", "tank.right"},
             "fills up to the outflow at x = " + fmt_number(f.length) +
                 " m: the water would run out of the tank at once; end the fill at a solid");
}

}  // namespace

void read_polygon_water(WaterBlock& b, const Origins& o, const CaseConfig& c) {
    const std::string key = "water." + b.name + ".points";
    try {
        b.region = scene::rings_of(scene::polygon_region(b.points, {}));
    } catch (const scene::GeometryError& e) {
        fail(o, {key}, std::string("the polygon ") + e.what());
    }
    set_bounds(b);
    if (b.x_min < -1e-12 || b.x_max > c.tank.length + 1e-12 || b.y_min < -1e-12 ||
        b.y_max > c.tank.height + 1e-12)
        fail(o, {key, "tank.length"},
             "reaches outside the tank (x = 0.." + fmt_number(c.tank.length) + " m, y = 0.." +
                 fmt_number(c.tank.height) + " m)");
    for (const bool across : {true, false})
        check_extent(o, c, b, across);
}

void check_water(CaseConfig& c, const Origins& o, const DrawnScene& d) {
    for (WaterBlock& b : c.water)
        if (b.shape == WaterShape::Fill) {
            fill_water(b, o, c, d.bodies, d.frame);
            for (const bool across : {true, false})
                check_extent(o, c, b, across);
        }
    check_tallest(o, c);
    check_overlaps(o, c);
}

}  // namespace wcmps::case_detail
