// SPDX-License-Identifier: MIT
// remedies.preset: the preset files cases/presets/<name>.toml (embedded at build time,
// cmake/wcmps_presets.cmake) merged under the case file and --set.
#include "engine/case/presets.hpp"

#include "engine/case/loader_internal.hpp"

#include <toml++/toml.h>

#include "case_presets_data.hpp"

namespace wcmps {

std::span<const std::string_view> preset_choices() {
    return generated::kPresetChoices;
}

std::optional<std::string_view> preset_text(std::string_view name) {
    for (std::size_t i = 0; i < generated::kPresetTexts.size(); ++i)
        if (generated::kPresetChoices[i + 1] == name) return generated::kPresetTexts[i];
    return std::nullopt;
}

namespace case_detail {

namespace {

/// The keys of the walls' continuity PND. A preset fills them only where the case leaves the
/// walls able to take it: the continuity PND (which they need), the wall pressure from the
/// walls' own PND (remedies.wall_pressure = "fluid" replaces it) and remedies.pnd_walls not set
/// false; the walls' own delta also needs the fluid's diffusion sum (pnd_diffusion > 0).
constexpr std::string_view kPndWalls = "remedies.pnd_walls";
constexpr std::string_view kPndDiffusionWalls = "remedies.pnd_diffusion_walls";

/// The preset file `name` as a table, its keys checked against the schema.
toml::table read_preset(const std::string& name, std::string_view text) {
    const std::string source = "cases/presets/" + name + ".toml";
    toml::table t;
    try {
        t = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        throw CaseError(source + ": malformed preset: " + std::string(e.description()));
    }
    std::vector<std::string> segs;
    check_leaves(t, segs, source);
    for (const char* own : {"remedies.preset", "solver.method"})
        if (t.at_path(own)) throw CaseError(source + ": a preset may not set " + own);
    return t;
}

/// The leaves of `t` as (path, node), depth first.
void leaves(const toml::table& t, const std::string& prefix,
            std::vector<std::pair<std::string, const toml::node*>>& out) {
    for (const auto& [k, n] : t) {
        const std::string path =
            prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const toml::table* sub = n.as_table())
            leaves(*sub, path, out);
        else
            out.emplace_back(path, &n);
    }
}

/// Set `path` to `value` in `root` unless the case or --set set it (or a table on its way is
/// not a table: resolve() reports that).
void fill(toml::table& root, const std::string& path, const toml::node& value, Origins& o) {
    const auto segs = split_path(path);
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
        if (!t->contains(segs[i])) t->insert(segs[i], toml::table{});
        t = t->get(segs[i])->as_table();
        if (!t) return;
    }
    if (t->contains(segs.back())) return;
    t->insert(segs.back(), value);
    o.preset.insert(path);
}

/// Whether the case as merged so far lets a preset put the walls on the continuity PND.
bool walls_may_take_continuity(const toml::table& root) {
    const std::string pnd = root.at_path("remedies.pnd").value<std::string>().value_or("");
    const std::string walls = root.at_path("remedies.wall_pressure")
                                  .value<std::string>()
                                  .value_or(default_text("remedies.wall_pressure"));
    return pnd == name_of(kPndModes, true) && walls == name_of(kWallPressures, false) &&
           root.at_path(kPndWalls).value_or(true);
}

}  // namespace

void apply_preset(toml::table& root, Origins& o) {
    // An unset preset is the schema's default (docs/defaults.md: the quiet preset).
    const toml::node* set = root.at_path("remedies.preset").node();
    const std::optional<std::string> name =
        set ? set->value<std::string>() : std::optional(default_text("remedies.preset"));
    if (!name || *name == preset_choices()[0]) return;  // not a string: resolve() says so
    const auto text = preset_text(*name);
    if (!text) {
        std::string list;
        for (const std::string_view c : preset_choices())
            list += (list.empty() ? "" : ", ") + std::string(c);
        fail(o, {"remedies.preset"},
             "'" + *name + "' is not a preset; the presets are " + list +
                 " (none, or the files cases/presets/<name>.toml)");
    }
    // The remedies cure the weakly compressible scheme only: for the implicit solvers a preset
    // fills nothing (the Zhou case, which sets one, also runs them).
    const std::string method =
        root.at_path("solver.method").value<std::string>().value_or(default_text("solver.method"));
    if (method != name_of(kMethods, Method::Wcmps)) return;
    const toml::table preset = read_preset(*name, *text);
    std::vector<std::pair<std::string, const toml::node*>> keys;
    leaves(preset, "", keys);
    for (const auto& [path, node] : keys)
        if (path != kPndWalls && path != kPndDiffusionWalls) fill(root, path, *node, o);
    if (!walls_may_take_continuity(root)) return;
    for (const auto& [path, node] : keys)
        if (path == kPndWalls) fill(root, path, *node, o);
    if (root.at_path("remedies.pnd_diffusion").value_or(0.0) > 0)
        for (const auto& [path, node] : keys)
            if (path == kPndDiffusionWalls) fill(root, path, *node, o);
}

}  // namespace case_detail
}  // namespace wcmps
