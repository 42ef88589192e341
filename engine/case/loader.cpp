// SPDX-License-Identifier: MIT
// The loader's entry points, the parse of the case text and of --set, and the removed options.
// The other stages: case_presets.cpp, case_resolve.cpp, case_build.cpp, case_probes.cpp,
// case_toml.cpp (case_loader_internal.hpp).
#include "engine/case/loader.hpp"

#include "engine/case/loader_internal.hpp"
#include "engine/case/schema.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wcmps {

namespace case_detail {

std::string Origins::of(const std::vector<std::string>& keys) const {
    for (const std::string& k : keys)
        if (const auto it = sets.find(k); it != sets.end()) return "--set " + it->second;
    for (const std::string& k : keys)  // a key of a table the problem is about
        for (const auto& [path, spec] : sets)
            if (path.starts_with(k + ".")) return "--set " + spec;
    for (const std::string& k : keys)
        if (preset.count(k)) return of({"remedies.preset"}) + " (remedies.preset filled " + k + ")";
    for (const std::string& k : keys)
        if (const auto it = lines.find(k); it != lines.end())
            return source + ":" + std::to_string(it->second);
    std::string parent = keys.empty() ? std::string() : keys.front();
    for (std::size_t dot = parent.rfind('.'); dot != std::string::npos; dot = parent.rfind('.')) {
        parent.erase(dot);
        if (const auto it = lines.find(parent); it != lines.end())
            return source + ":" + std::to_string(it->second);
        for (const auto& [k, spec] : sets)
            if (k.starts_with(parent + ".")) return "--set " + spec;
    }
    return source;
}

void fail_at(const std::string& at, std::string_view key, const std::string& what) {
    throw CaseError(at + ": key '" + std::string(key) + "': " + what);
}

void fail(const Origins& o, const std::vector<std::string>& keys, const std::string& what,
          const std::string& named) {
    throw CaseError(o.of(keys) + ": key '" + (named.empty() ? keys.front() : named) + "': " + what);
}

std::vector<std::string> split_path(std::string_view path) {
    std::vector<std::string> out;
    std::size_t b = 0;
    while (true) {
        const std::size_t e = path.find('.', b);
        out.emplace_back(
            path.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
        if (e == std::string_view::npos) break;
        b = e + 1;
    }
    return out;
}

bool matches(std::string_view pattern, const std::vector<std::string>& segs) {
    const auto p = split_path(pattern);
    if (p.size() != segs.size()) return false;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p[i] != "*" && p[i] != segs[i]) return false;
    return true;
}

const KeySpec* spec_of(const std::vector<std::string>& segs) {
    for (const KeySpec& s : case_schema())
        if (matches(s.path, segs)) return &s;
    return nullptr;
}

std::string join(const std::vector<std::string>& segs) {
    std::string s;
    for (std::size_t i = 0; i < segs.size(); ++i)
        s += (i ? "." : "") + segs[i];
    return s;
}

std::string fmt_number(double v) {
    std::ostringstream os;
    os.precision(3);
    os << v;
    return os.str();
}

std::string fmt_floor(double v) {
    if (!(v > 0)) return fmt_number(v);
    const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
    return fmt_number(std::floor(v / unit * (1 + 1e-12)) * unit);
}

std::string default_text(std::string_view path) {
    const KeySpec* k = spec_of(split_path(path));
    return toml::parse("v = " + std::string(k->def))["v"].value<std::string>().value();
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> d(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        d[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t prev = d[0];
        d[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cur = d[j];
            d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
            prev = cur;
        }
    }
    return d[b.size()];
}

/// The schema path with the user's names substituted, closest to `key`.
std::string suggestion(const std::vector<std::string>& segs) {
    std::string best;
    std::size_t best_d = 4;  // suggest only close matches
    const std::string key = join(segs);
    for (const KeySpec& k : case_schema()) {
        auto p = split_path(k.path);
        for (std::size_t i = 0; i < p.size() && i < segs.size(); ++i)
            if (p[i] == "*") p[i] = segs[i];
        const std::string cand = join(p);
        const std::size_t d = edit_distance(key, cand);
        if (d < best_d) {
            best_d = d;
            best = cand;
        }
    }
    return best;
}

std::string where(const toml::node& n, std::string_view source) {
    std::ostringstream os;
    os << source;
    if (n.source().begin.line > 0) os << ":" << n.source().begin.line;
    return os.str();
}

/// An option removed on 2026-12-18 (docs/notebook/2026-12-18-removed-options.md): kept only to
/// reproduce a variant that the studies rejected. The key is gone from the schema; a case that
/// sets it to the value the engine now always uses loads (old resolved cases and checkpoints
/// list every key), any other value is refused with what to do.
struct RemovedKey {
    std::string_view path;
    std::string_view kept;     ///< the value the engine now always uses
    std::string_view reason;   ///< why the other values went
    std::string_view instead;  ///< what the engine does now
};

// clang-format off
constexpr std::array kRemovedKeys{
    RemovedKey{"implicit_mps.weight", "cubic", "Koshizuka-Oka's re/r - 1 is singular at r = 0 and no still tank or Zhou run held with it", "implicit MPS uses the cubic weight (1 - r/re)^3"},
    RemovedKey{"sps.nut_gradient", "fluid", "with the walls' nu_t = 0 in grad nu_t the SPS term pushed films sliding over a wall forward (IISPH blew up on LaRocque)", "grad nu_t takes fluid neighbours only"},
    RemovedKey{"walls.dummy_pressure", "wall", "dummies with their own cut-support pressure (eos) or none let the pressure gradient pull the fluid into the wall", "dummies take their wall-layer parent's pressure plus rho0 g (y_wall - y)"},
    RemovedKey{"remedies.pnd_rate", "kernel", "the continuity PND advanced by -n div u drifted from the particles and stopped the Zhou runs", "the continuity PND is advanced by the exact kernel rate"},
};
// clang-format on

const RemovedKey* removed_key(const std::string& path) {
    for (const RemovedKey& r : kRemovedKeys)
        if (r.path == path) return &r;
    return nullptr;
}

/// The message for a removed key that is set to a value other than the kept one.
std::string removed_message(const RemovedKey& r, const toml::node& value) {
    std::ostringstream v;
    if (const auto* s = value.as_string())
        v << '"' << s->get() << '"';
    else
        v << "this value";
    return "key '" + std::string(r.path) + "': " + v.str() +
           " was removed in this version: " + std::string(r.reason) + "; " +
           std::string(r.instead) + ": delete the key; see " +
           "docs/notebook/2026-12-18-removed-options.md";
}

/// Whether `value` of the removed key `r` is the one the engine now always uses.
bool is_kept(const RemovedKey& r, const toml::node& value) {
    return value.value<std::string>() == std::string(r.kept);
}

}  // namespace

void record_lines(const toml::table& t, const std::string& prefix, Origins& o) {
    for (const auto& [k, node] : t) {
        const std::string path =
            prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        const long line = static_cast<long>(node.source().begin.line);
        if (line > 0) o.lines.emplace(path, line);
        if (const toml::table* sub = node.as_table()) record_lines(*sub, path, o);
    }
}

void check_leaves(const toml::table& t, std::vector<std::string>& segs, std::string_view source) {
    for (const auto& [k, node] : t) {
        segs.emplace_back(k.str());
        const std::string key = join(segs);
        if (segs.back().find('.') != std::string::npos || segs.back().empty())
            throw CaseError(where(node, source) + ": key '" + key +
                            "': names may not be empty or contain '.'");
        const KeySpec* spec = spec_of(segs);
        const RemovedKey* removed = removed_key(key);
        if (const toml::table* sub = node.as_table()) {
            check_leaves(*sub, segs, source);
        } else if (removed) {
            if (!is_kept(*removed, node))
                throw CaseError(where(node, source) + ": " + removed_message(*removed, node));
        } else if (node.is_array() && !(spec && is_list_type(spec->type))) {
            throw CaseError(where(node, source) + ": key '" + key +
                            "': " + (spec ? "must not be a list" : "unknown key"));
        } else if (!spec) {
            // A table where the schema has a leaf, or a leaf nobody declared.
            std::string msg = where(node, source) + ": unknown key '" + key + "'";
            const std::string sug = suggestion(segs);
            if (!sug.empty()) msg += " (did you mean '" + sug + "'?)";
            msg += "; `--list-keys` prints every key";
            throw CaseError(msg);
        }
        segs.pop_back();
    }
}

namespace {
/// Parse a --set value: a TOML value if it is one, else a bare string.
toml::node_view<toml::node> parse_value(const std::string& text, toml::table& holder) {
    try {
        holder = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
        holder = toml::table{};
        holder.insert("v", text);
    }
    return holder["v"];
}
}  // namespace

void apply_override(toml::table& root, const std::string& spec, Origins& o) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
        throw CaseError("--set '" + spec + "': expected KEY=VALUE, e.g. --set time.end=0.5");
    const std::string key = spec.substr(0, eq);
    const auto segs = split_path(key);
    toml::table holder;
    const auto v = parse_value(spec.substr(eq + 1), holder);
    if (const RemovedKey* removed = removed_key(join(segs))) {
        if (!is_kept(*removed, *v.node()))
            throw CaseError("--set " + spec + ": " + removed_message(*removed, *v.node()));
    } else if (!spec_of(segs)) {
        std::string msg = "--set " + spec + ": unknown key '" + key + "'";
        const std::string sug = suggestion(segs);
        if (!sug.empty()) msg += " (did you mean '" + sug + "'?)";
        throw CaseError(msg);
    }
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
        toml::node* n = t->get(segs[i]);
        if (!n) {
            t->insert(segs[i], toml::table{});
            n = t->get(segs[i]);
        }
        if (!n->is_table()) throw CaseError("--set " + spec + ": '" + segs[i] + "' is not a table");
        t = n->as_table();
    }
    t->insert_or_assign(segs.back(), *v.node());
    o.sets[join(segs)] = spec;  // the last --set of a key wins, and is the one to name
}

void drop_removed_keys(toml::table& root) {
    for (const RemovedKey& r : kRemovedKeys) {
        const auto segs = split_path(r.path);
        if (toml::table* t = root[segs[0]].as_table()) t->erase(segs[1]);
    }
}

}  // namespace case_detail

using namespace case_detail;

CaseConfig load_case_text(std::string_view text, std::string_view source, std::string case_dir,
                          const std::vector<std::string>& overrides) {
    toml::table root;
    try {
        root = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        std::ostringstream os;
        os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
           << ": malformed case file: " << e.description();
        throw CaseError(os.str());
    }
    std::vector<std::string> segs;
    check_leaves(root, segs, source);
    Origins o;
    o.source = std::string(source);
    record_lines(root, "", o);
    drop_legacy_probe_defaults(root);
    for (const std::string& s : overrides)
        apply_override(root, s, o);
    drop_removed_keys(root);
    apply_preset(root, o);
    resolve(root, o);
    CaseConfig c = build(root, o);
    c.source_path = std::string(source);
    c.case_dir = std::move(case_dir);
    check_references(c, o);
    check_solids(c, o);
    const DrawnScene drawn = draw_scene(c);
    check_water(c, o, drawn);
    check_sensors(c, o, drawn);
    c.toml_text = format_case(root);
    return c;
}

std::string restart_signature(const CaseConfig& c) {
    // Everything that shapes the particles' evolution, and the probes (their rows so far are
    // carried over): the resolved case without the output keys, the analysis (reference,
    // oscillation), the description and time.end.
    toml::table root =
        toml::parse(std::string_view(c.toml_text), std::string_view("<resolved case>"));
    root.erase("output");
    root.erase("reference");
    root.erase("oscillation");
    if (toml::table* cs = root["case"].as_table()) cs->erase("description");
    if (toml::table* tm = root["time"].as_table()) tm->erase("end");
    return format_case(root);
}

CaseConfig load_case_file(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CaseError(path + ": cannot open the case file");
    std::ostringstream os;
    os << in.rdbuf();
    const std::string text = os.str();
    if (text.size() > (1u << 22)) throw CaseError(path + ": case file larger than 4 MiB");
    // The folder as an absolute path: it is stored in checkpoints and summary.json, and a
    // restart or a plot from another working folder must find the references.
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir = fs::absolute(fs::path(path), ec).parent_path().lexically_normal();
    if (ec) dir = fs::path(path).parent_path();
    return load_case_text(text, path, dir.string(), overrides);
}

}  // namespace wcmps
