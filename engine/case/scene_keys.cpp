// SPDX-License-Identifier: MIT
// The scene's geometry from a resolved case: the extent checks, the water blocks (size, place,
// overlaps), the gate and the solids (solid_keys.cpp).
#include "engine/case/loader_internal.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::case_detail {

namespace {

/// The smallest water block and tallest column, in particle layers (read_block(): why).
constexpr long long kMinBlockLayers = 4;
constexpr long long kMinColumnLayers = 8;

/// The block `name` of [water], checked against the tank and the particle spacing.
WaterBlock read_block(const toml::table& b, const std::string& name, const Origins& o,
                      const CaseConfig& c) {
    const std::string key = "water." + name;
    const Real l0 = c.spacing, L = c.tank.length, H = c.tank.height;
    WaterBlock blk{name, real_at(b, "x_min"), real_at(b, "x_max"), real_at(b, "y_min"),
                   real_at(b, "y_max")};
    if (!(blk.x_max > blk.x_min)) fail(o, {key + ".x_max", key + ".x_min"}, "must exceed x_min");
    if (!(blk.y_max > blk.y_min)) fail(o, {key + ".y_max", key + ".y_min"}, "must exceed y_min");
    if (blk.x_max > L + 1e-12)
        fail(o, {key + ".x_max", "tank.length"},
             "lies outside the tank (tank.length = " + fmt_number(L) + " m)");
    if (blk.y_max > H + 1e-12)
        fail(o, {key + ".y_max", "tank.height"},
             "lies above the tank walls (tank.height = " + fmt_number(H) + " m)");
    // The scene gives a block round(extent / l0) lattice columns and rows. Below a free surface
    // the number density of the two outer layers falls short of beta n0 (at re = 4 l0 on the
    // lattice: 0.63 n0 and 0.91 n0, then 0.99 n0), so they are free-surface particles with
    // p = 0, and only from the fourth layer (re/l0) on has a particle the full kernel support.
    // A block of fewer layers is all surface: no pressure, no interior (a film of 2 layers
    // slides as loose particles).
    for (const bool across : {true, false}) {
        const Real extent = across ? blk.x_max - blk.x_min : blk.y_max - blk.y_min;
        const long long layers = std::llround(extent / l0);
        if (layers >= kMinBlockLayers) continue;
        const std::string lo = key + (across ? ".x_min" : ".y_min");
        const std::string hi = key + (across ? ".x_max" : ".y_max");
        fail(o, {hi, lo, "particles.spacing"},
             "is " + std::to_string(layers) + " particle spacings " + (across ? "wide" : "high") +
                 " (" + fmt_number(extent) + " m at particles.spacing = " + fmt_number(l0) +
                 " m); a water block needs at least 4 in x and in y, the kernel radius "
                 "re = 4 l0: below a free surface the two outer layers are free-surface "
                 "particles (n* < beta n0, p = 0), so a thinner block has no layer with "
                 "the full kernel support. Use particles.spacing <= " +
                 fmt_floor(extent / (kMinBlockLayers - 0.5)) + " m",
             key);
    }
    return blk;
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
        fail(o, {key + ".y_max", key + ".y_min", "particles.spacing"},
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

void read_gate(const toml::table& g, const Origins& o, CaseConfig& c) {
    c.gate.enabled = true;
    for (const char* req : {"x", "height", "lift_speed"})
        if (!g.get(req)) fail(o, {std::string("gate.") + req}, "is required when [gate] is given");
    c.gate.x = real_at(g, "x");
    c.gate.height = real_at(g, "height");
    c.gate.lift_speed = real_at(g, "lift_speed");
    c.gate.lift_start = real_at(g, "lift_start");
    c.gate.instant = bool_at(g, "instant");
    if (c.gate.x >= c.tank.length) fail(o, {"gate.x", "tank.length"}, "lies outside the tank");
    if (c.gate.height > c.tank.height + 1e-12)
        fail(o, {"gate.height", "tank.height"}, "exceeds tank.height");
}

}  // namespace

void build_geometry(const toml::table& t, const Origins& o, CaseConfig& c) {
    for (const auto& [extent, key] :
         {std::pair{c.tank.length, "tank.length"}, std::pair{c.tank.height, "tank.height"}})
        if (extent / c.spacing > 2.0e5)
            fail(o, {std::string(key), "particles.spacing"},
                 "is more than 200000 particle spacings: reduce it or coarsen "
                 "particles.spacing");
    if (const toml::table* w = t["water"].as_table())
        for (const auto& [k, node] : *w)
            c.water.push_back(read_block(*node.as_table(), std::string(k.str()), o, c));
    if (c.water.empty()) fail(o, {"water"}, "at least one [water.<name>] block is required");
    check_tallest(o, c);
    check_overlaps(o, c);
    if (const toml::table* g = t["gate"].as_table()) read_gate(*g, o, c);
    read_solids(t, o, c);
}

}  // namespace wcmps::case_detail
