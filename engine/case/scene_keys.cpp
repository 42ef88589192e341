// SPDX-License-Identifier: MIT
// The scene's geometry from a resolved case: the extent checks, the water blocks (size, place,
// overlaps), the gate and the solids (solid_keys.cpp).
#include "engine/case/loader_internal.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::case_detail {

namespace {

/// The block `name` of [water], checked against the tank; a fill's region and extent are
/// found once the solids are known (check_water).
WaterBlock read_block(const toml::table& b, const std::string& name, const Origins& o,
                      const CaseConfig& c) {
    const std::string key = "water." + name;
    const Real L = c.tank.length, H = c.tank.height;
    WaterBlock blk;
    blk.name = name;
    blk.shape = value_of(kWaterShapes, b["shape"].value<std::string>().value_or("box")).value();
    if (blk.shape == WaterShape::Box) {
        blk.x_min = real_at(b, "x_min");
        blk.x_max = real_at(b, "x_max");
        blk.y_min = real_at(b, "y_min");
        blk.y_max = real_at(b, "y_max");
        if (!(blk.x_max > blk.x_min))
            fail(o, {key + ".x_max", key + ".x_min"}, "must exceed x_min");
        if (!(blk.y_max > blk.y_min))
            fail(o, {key + ".y_max", key + ".y_min"}, "must exceed y_min");
        if (blk.x_max > L + 1e-12)
            fail(o, {key + ".x_max", "tank.length"},
                 "lies outside the tank (tank.length = " + fmt_number(L) + " m)");
        if (blk.y_max > H + 1e-12)
            fail(o, {key + ".y_max", "tank.height"},
                 "lies above the tank walls (tank.height = " + fmt_number(H) + " m)");
        for (const bool across : {true, false})
            check_extent(o, c, blk, across);
    } else if (blk.shape == WaterShape::Polygon) {
        for (const toml::node& p : *b["points"].as_array())
            blk.points.push_back({(*p.as_array())[0].value<double>().value(),
                                  (*p.as_array())[1].value<double>().value()});
        read_polygon_water(blk, o, c);
    } else {
        const toml::array& sd = *b["seed"].as_array();
        blk.seed = {sd[0].value<double>().value(), sd[1].value<double>().value()};
        blk.level = real_at(b, "level");
        if (blk.level > H + 1e-12)
            fail(o, {key + ".level", "tank.height"},
                 "lies above the tank walls (tank.height = " + fmt_number(H) +
                     " m): the fill would spill over them");
        // Until the solids are known: the tank below the level.
        blk.x_max = L;
        blk.y_max = blk.level;
    }
    return blk;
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
    if (const toml::table* g = t["gate"].as_table()) read_gate(*g, o, c);
    read_solids(t, o, c);
}

}  // namespace wcmps::case_detail
