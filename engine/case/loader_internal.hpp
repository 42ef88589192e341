// SPDX-License-Identifier: MIT
/// \file
/// \brief The stages of the case loader, shared by its files (not a public interface):
/// loader.cpp (parse, --set, removed keys, entry points), presets.cpp (remedies.preset),
/// resolve.cpp (types, ranges, defaults), build.cpp (toml -> CaseConfig),
/// probe_keys.cpp (probes and their reference files) and toml_text.cpp (the resolved text).
#pragma once

#include "engine/case/config.hpp"
#include "engine/case/loader.hpp"
#include "engine/case/schema.hpp"
#include "engine/scene/solids.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace wcmps::case_detail {

/// Where each value of a case came from, for the messages (issue 22): a `--set KEY=VALUE`, a
/// line of the case text, or the case text as a whole (a default, a key that is missing).
struct Origins {
    std::string source;                       ///< the case file, <embedded ...>, <checkpoint ...>
    std::map<std::string, long> lines;        ///< key or table path -> line in the case text
    std::map<std::string, std::string> sets;  ///< key path -> the KEY=VALUE of its --set
    std::set<std::string> preset;             ///< keys filled by remedies.preset

    /// The origin of a problem that involves `keys`: the --set that gave one of them (a value
    /// from the command line is what made the case fail), or a key of one of them that is a
    /// table; else the line of the first that the case text holds; else the line of the table
    /// that should hold the first key (or the --set that made that table); else the case text.
    std::string of(const std::vector<std::string>& keys) const;
};

/// A problem with a key, located by the caller: "<at>: key '<key>': <what>".
[[noreturn]] void fail_at(const std::string& at, std::string_view key, const std::string& what);

/// A problem that involves `keys`: "<origin>: key '<named>': <what>" (Origins::of), `named` by
/// default the first key.
[[noreturn]] void fail(const Origins& o, const std::vector<std::string>& keys,
                       const std::string& what, const std::string& named = "");

std::vector<std::string> split_path(std::string_view path);
std::string join(const std::vector<std::string>& segs);
/// Whether the key `segs` matches the schema path `pattern` (`*` matches any name).
bool matches(std::string_view pattern, const std::vector<std::string>& segs);
/// The schema row of `segs`, or nullptr.
const KeySpec* spec_of(const std::vector<std::string>& segs);

/// A number as the messages print it: 3 significant digits (1.5, 0.683, 2.2e-05).
std::string fmt_number(double v);
/// A positive number rounded down to 3 significant digits (a bound the message may quote: the
/// printed value must still satisfy it).
std::string fmt_floor(double v);

/// The schema default of a text key (e.g. "wcmps" for solver.method).
std::string default_text(std::string_view path);

// ---- Stages, in the order load_case_text runs them ----
/// Refuse names with '.', lists where the schema has none, unknown keys (with a suggestion) and
/// removed options (with what to do); `source` names the text.
void check_leaves(const toml::table& t, std::vector<std::string>& segs, std::string_view source);
/// Record the line of every key and table of the case text.
void record_lines(const toml::table& t, const std::string& prefix, Origins& o);
/// Drop the probe keys that a resolver before issue 22 filled for every kind (resolve.cpp).
void drop_legacy_probe_defaults(toml::table& root);
/// Apply one --set KEY=VALUE.
void apply_override(toml::table& root, const std::string& spec, Origins& o);
/// Drop the removed keys that hold the value the engine now always uses (old resolved cases and
/// checkpoints list them).
void drop_removed_keys(toml::table& root);
/// remedies.preset: merge the preset file under the case and --set (presets.cpp).
void apply_preset(toml::table& root, Origins& o);
/// Check every key's type and range, fill the defaults (resolve.cpp).
void resolve(toml::table& root, const Origins& o);
/// The typed configuration of a resolved case, with the checks of several keys (build.cpp).
CaseConfig build(const toml::table& t, const Origins& o);
/// The water blocks and the gate, with their checks (scene_keys.cpp).
void build_geometry(const toml::table& t, const Origins& o, CaseConfig& c);
/// A polygon water body's region and checks (water_keys.cpp), as its keys are read.
void read_polygon_water(WaterBlock& b, const Origins& o, const CaseConfig& c);
/// The scene's bodies drawn once for the checks that need them (solid_keys.cpp), after
/// check_solids has refused every solid that cannot be drawn.
struct DrawnScene {
    scene::SceneFrame frame;
    std::vector<scene::Body> bodies;
};
/// The frame of the case's modelled tank (its length after tank.truncate, its wall band).
scene::SceneFrame frame_of(const CaseConfig& c);
DrawnScene draw_scene(const CaseConfig& c);
/// The water bodies once the solids are drawn (water_keys.cpp): the fills' regions, every body's
/// extent, the tallest column, overlaps.
void check_water(CaseConfig& c, const Origins& o, const DrawnScene& d);
/// One body's extent across (x) or up (y): at least 4 lattice points (water_keys.cpp).
void check_extent(const Origins& o, const CaseConfig& c, const WaterBlock& b, bool across);
/// The solids' keys (solid_keys.cpp), shape by shape.
void read_solids(const toml::table& t, const Origins& o, CaseConfig& c);
/// Read the solids' profile files and check the drawn regions (solid_keys.cpp), once the case
/// folder is known.
void check_solids(CaseConfig& c, const Origins& o);
/// The wall-pressure sensors on bodies (solid_keys.cpp): their face point, tangent and normal on
/// the body's wetted outline; refused farther than l0 from it.
void check_sensors(CaseConfig& c, const Origins& o, const DrawnScene& d);
/// The probes (probe_keys.cpp), after the scene and time.end are built.
void build_probes(const toml::table& t, const Origins& o, CaseConfig& c);
/// Read and check the probes' reference and peer files (probe_keys.cpp).
void check_references(CaseConfig& c, const Origins& o);
/// The resolved case as TOML text with the shortest exact numbers (toml_text.cpp).
std::string format_case(const toml::table& root);

// ---- Reading a resolved table (every key is present and of its type) ----
double real_at(const toml::table& t, std::string_view path);
bool bool_at(const toml::table& t, std::string_view path);
std::string str_at(const toml::table& t, std::string_view path);
std::int64_t int_at(const toml::table& t, std::string_view path);
/// The value of a key that takes a name (resolve() has checked it is one of `table`'s).
template <class E, std::size_t N>
E named_at(const toml::table& t, std::string_view path, const std::array<Named<E>, N>& table) {
    return value_of(table, str_at(t, path)).value();
}

}  // namespace wcmps::case_detail
