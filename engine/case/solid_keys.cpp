// SPDX-License-Identifier: MIT
// The solids of a resolved case ([solids.<name>]): the keys each shape takes, the profile files,
// and the checks that need the drawn regions (engine/scene/solids.hpp): every refusal names the
// key (or the file and line) and the problem, before anything is built or written.
#include "engine/case/loader_internal.hpp"
#include "engine/io/profile_csv.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/solids.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace wcmps::case_detail {

namespace {

/// The keys of [solids.<name>] that each shape uses (beside shape, rotate, pivot, offset, add,
/// subtract, which every shape takes), required or optional.
struct ShapeKeys {
    SolidShape shape;
    std::vector<std::string_view> required, optional;
};
const std::array<ShapeKeys, 5> kShapeKeys{{
    {SolidShape::Box, {"x_min", "x_max", "y_min", "y_max"}, {}},
    {SolidShape::Polygon, {"points"}, {"holes"}},
    {SolidShape::Circle, {"centre", "radius"}, {}},
    {SolidShape::Polyline, {"points"}, {"close"}},
    {SolidShape::Profile, {"file"}, {"close"}},
}};
constexpr std::array<std::string_view, 7> kEveryShape{"shape", "rotate",   "pivot",       "offset",
                                                      "add",   "subtract", "moment_about"};

Point2 point_at(const toml::table& t, std::string_view key) {
    const toml::array& a = *t[key].as_array();
    return {a[0].value<double>().value(), a[1].value<double>().value()};
}

std::vector<Point2> points_at(const toml::node& n) {
    std::vector<Point2> out;
    for (const toml::node& p : *n.as_array())
        out.push_back({(*p.as_array())[0].value<double>().value(),
                       (*p.as_array())[1].value<double>().value()});
    return out;
}

std::vector<std::string> names_at(const toml::table& t, std::string_view key) {
    std::vector<std::string> out;
    if (const toml::array* a = t[key].as_array())
        for (const toml::node& n : *a)
            out.push_back(n.value<std::string>().value());
    return out;
}

SolidConfig read_solid(const toml::table& b, const std::string& name, const Origins& o) {
    const std::string key = "solids." + name;
    SolidConfig s;
    s.name = name;
    s.shape = value_of(kSolidShapes, b["shape"].value<std::string>().value()).value();
    const ShapeKeys& use = *std::find_if(kShapeKeys.begin(), kShapeKeys.end(),
                                         [&](const ShapeKeys& u) { return u.shape == s.shape; });
    const std::string shape(name_of(kSolidShapes, s.shape));
    for (const auto& [k, node] : b) {
        const std::string_view leaf = k.str();
        const auto in = [leaf](const auto& list) {
            return std::find(list.begin(), list.end(), leaf) != list.end();
        };
        if (!in(kEveryShape) && !in(use.required) && !in(use.optional))
            fail(o, {key + "." + std::string(leaf), key + ".shape"},
                 "has no effect on a " + shape + " solid: remove it");
    }
    for (const std::string_view req : use.required)
        if (!b.contains(req))
            fail(o, {key + "." + std::string(req), key + ".shape"},
                 "is required for a " + shape + " solid");
    if (s.shape == SolidShape::Box) {
        s.x_min = b["x_min"].value<double>().value();
        s.x_max = b["x_max"].value<double>().value();
        s.y_min = b["y_min"].value<double>().value();
        s.y_max = b["y_max"].value<double>().value();
        if (!(s.x_max > s.x_min)) fail(o, {key + ".x_max", key + ".x_min"}, "must exceed x_min");
        if (!(s.y_max > s.y_min)) fail(o, {key + ".y_max", key + ".y_min"}, "must exceed y_min");
    }
    if (const toml::node* n = b.get("points")) s.points = points_at(*n);
    if (const toml::array* h = b["holes"].as_array())
        for (const toml::node& ring : *h)
            s.holes.push_back(points_at(ring));
    if (b.contains("centre")) s.centre = point_at(b, "centre");
    if (b.contains("radius")) s.radius = b["radius"].value<double>().value();
    if (b.contains("file")) s.file = b["file"].value<std::string>().value();
    if (b.contains("close"))
        s.close = value_of(kSolidSides, b["close"].value<std::string>().value()).value();
    if (b.contains("rotate")) s.rotate = b["rotate"].value<double>().value();
    if (b.contains("pivot")) s.pivot = point_at(b, "pivot");
    if (b.contains("offset")) s.offset = point_at(b, "offset");
    if (b.contains("moment_about")) s.moment_about = point_at(b, "moment_about");
    s.add = names_at(b, "add");
    s.subtract = names_at(b, "subtract");
    if (s.file.empty() && s.shape == SolidShape::Profile)
        fail(o, {key + ".file"}, "must name a CSV file");
    return s;
}

/// The profile's points from its file (relative to the case folder).
void read_profile_file(SolidConfig& s, const std::string& case_dir, const Origins& o) {
    namespace fs = std::filesystem;
    const fs::path path =
        fs::path(s.file).is_absolute() ? fs::path(s.file) : fs::path(case_dir) / s.file;
    const int sorted = s.close == SolidSide::Below || s.close == SolidSide::Above ? 0 : 1;
    try {
        s.points = read_profile(path.string(), sorted);
    } catch (const std::runtime_error& e) {
        fail(o, {"solids." + s.name + ".file"}, e.what());
    }
}

/// The key and the problem of a GeometryError ("solids.<name>.<key>: what").
[[noreturn]] void fail_geometry(const Origins& o, const scene::GeometryError& e) {
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    fail(o, {what.substr(0, colon)}, colon == std::string::npos ? what : what.substr(colon + 2));
}
}  // namespace

void read_solids(const toml::table& t, const Origins& o, CaseConfig& c) {
    if (const toml::table* s = t["solids"].as_table())
        for (const auto& [k, node] : *s)
            c.solids.push_back(read_solid(*node.as_table(), std::string(k.str()), o));
}

scene::SceneFrame frame_of(const CaseConfig& c) {
    const SceneInfo extent = scene_extent(c, c.mps.re * c.spacing);
    return scene::scene_frame(c, extent.length, extent.wall_layers);
}

DrawnScene draw_scene(const CaseConfig& c) {
    DrawnScene d{frame_of(c), {}};
    d.bodies = scene::scene_bodies(c, d.frame);
    return d;
}

void check_solids(CaseConfig& c, const Origins& o) {
    if (c.solids.empty()) return;
    for (SolidConfig& s : c.solids)
        if (s.shape == SolidShape::Profile) read_profile_file(s, c.case_dir, o);
    const scene::SceneFrame f = frame_of(c);
    const scene::Region inner = scene::box_region(0, f.length, 0, f.top);
    const scene::Region gate =
        c.gate.enabled ? scene::box_region(c.gate.x, c.gate.x + f.wall, 0, c.gate.height)
                       : scene::Region{};
    for (std::size_t k = 0; k < c.solids.size(); ++k) {
        scene::Region r;
        try {
            r = scene::solid_region(c.solids, k, f);
        } catch (const scene::GeometryError& e) {
            fail_geometry(o, e);
        }
        if (scene::is_part(c.solids, k)) continue;
        const std::string key = "solids." + c.solids[k].name;
        if (!(scene::area(scene::intersection(r, inner)) > 0))
            fail(o, {key + ".shape"},
                 "lies outside the tank (its inner box x = 0.." + fmt_number(f.length) +
                     " m, y = 0.." + fmt_number(f.top) +
                     " m): a solid must reach into the space the water can fill");
        if (!gate.empty() && scene::area(scene::intersection(r, gate)) > 1e-12 * f.l0 * f.l0)
            fail(o, {key + ".shape", "gate.x"},
                 "overlaps the gate (x = " + fmt_number(c.gate.x) + ".." +
                     fmt_number(c.gate.x + f.wall) +
                     " m): the gate moves, and may touch a solid but not overlap it");
    }
}

void check_sensors(CaseConfig& c, const Origins& o, const DrawnScene& drawn) {
    if (c.solids.empty() && std::none_of(c.probes.begin(), c.probes.end(),
                                         [](const ProbeConfig& p) { return !p.solid.empty(); }))
        return;
    const scene::SceneFrame& f = drawn.frame;
    const std::vector<scene::Body>& bodies = drawn.bodies;
    const std::vector<scene::WetSegment> wet = scene::wetted_boundary(bodies, f);
    // A depth gauge over a bed reads the depth above it: the top of the solid that holds the
    // floor under the gauge (a sill, a slope; not a box held above the floor).
    const scene::Region solid = scene::fixed_union(bodies);
    for (ProbeConfig& p : c.probes)
        if (p.kind == ProbeKind::Depth) p.bed = scene::bed_height(solid, p.x, f);
    for (ProbeConfig& p : c.probes) {
        if (p.solid.empty()) continue;
        const std::string key = "probes." + p.name;
        const auto b = std::find_if(bodies.begin(), bodies.end(),
                                    [&p](const scene::Body& x) { return x.name == p.solid; });
        if (b == bodies.end()) {
            std::string names;
            for (const scene::Body& x : bodies)
                names += (names.empty() ? "" : ", ") + x.name;
            fail(o, {key + ".solid"},
                 "there is no body '" + p.solid + "' (the bodies: " + names + ")");
        }
        // The nearest point of the body's wetted outline, and that piece's direction.
        const scene::Point at(p.at[0], p.at[1]);
        Real best = 1e300;
        for (const scene::WetSegment& w : wet) {
            if (w.body != b->id) continue;
            const scene::Point q = scene::nearest_point(at, w.s);
            const Real d = std::hypot(q.x() - at.x(), q.y() - at.y());
            if (d >= best) continue;
            best = d;
            const Real tx = w.s.b.x() - w.s.a.x(), ty = w.s.b.y() - w.s.a.y();
            const Real len = std::hypot(tx, ty);
            p.face_point = {q.x(), q.y()};
            p.face_tangent = {tx / len, ty / len};
            p.face_normal = {-ty / len, tx / len};  // into the solid, on the segment's left
        }
        if (!(best <= c.spacing))
            fail(o, {key + ".at", key + ".solid"},
                 best > 1e299 ? "the body '" + p.solid + "' has no outline the water can reach"
                              : "lies " + fmt_number(best) + " m from the wetted outline of '" +
                                    p.solid + "', more than l0 = " + fmt_number(c.spacing) +
                                    " m: place the sensor on its face");
        p.body = b->id;
    }
}

}  // namespace wcmps::case_detail
