// SPDX-License-Identifier: MIT
#include "engine/case_loader.hpp"

#include "engine/case_schema.hpp"
#include "engine/io/series_csv.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace wcmps {

namespace {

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

std::string join(const std::vector<std::string>& segs) {
    std::string s;
    for (std::size_t i = 0; i < segs.size(); ++i)
        s += (i ? "." : "") + segs[i];
    return s;
}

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

/// A number as the messages print it: 3 significant digits (1.5, 0.683, 2.2e-05).
std::string fmt_number(double v) {
    std::ostringstream os;
    os.precision(3);
    os << v;
    return os.str();
}

/// A positive number rounded down to 3 significant digits (a bound the message may quote: the
/// printed value must still satisfy it).
std::string fmt_floor(double v) {
    if (!(v > 0)) return fmt_number(v);
    const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
    return fmt_number(std::floor(v / unit * (1 + 1e-12)) * unit);
}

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
    std::string of(const std::vector<std::string>& keys) const {
        for (const std::string& k : keys)
            if (const auto it = sets.find(k); it != sets.end()) return "--set " + it->second;
        for (const std::string& k : keys)  // a key of a table the problem is about
            for (const auto& [path, spec] : sets)
                if (path.starts_with(k + ".")) return "--set " + spec;
        for (const std::string& k : keys)
            if (preset.count(k))
                return of({"remedies.preset"}) + " (remedies.preset filled " + k + ")";
        for (const std::string& k : keys)
            if (const auto it = lines.find(k); it != lines.end())
                return source + ":" + std::to_string(it->second);
        std::string parent = keys.empty() ? std::string() : keys.front();
        for (std::size_t dot = parent.rfind('.'); dot != std::string::npos;
             dot = parent.rfind('.')) {
            parent.erase(dot);
            if (const auto it = lines.find(parent); it != lines.end())
                return source + ":" + std::to_string(it->second);
            for (const auto& [k, spec] : sets)
                if (k.starts_with(parent + ".")) return "--set " + spec;
        }
        return source;
    }
};

/// The smallest water block and tallest column, in particle layers (build(): why).
constexpr long long kMinBlockLayers = 4;
constexpr long long kMinColumnLayers = 8;

/// A problem with a key, located by the caller: "<at>: key '<key>': <what>".
[[noreturn]] void fail_at(const std::string& at, std::string_view key, const std::string& what) {
    throw CaseError(at + ": key '" + std::string(key) + "': " + what);
}

/// A problem that involves `keys`: "<origin>: key '<named>': <what>" (Origins::of), `named` by
/// default the first key.
[[noreturn]] void fail(const Origins& o, const std::vector<std::string>& keys,
                       const std::string& what, const std::string& named = "") {
    throw CaseError(o.of(keys) + ": key '" + (named.empty() ? keys.front() : named) + "': " + what);
}

/// Record the line of every key and table of the case text (before --set and the defaults
/// add nodes without one).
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
        if (segs.back().find('.') != std::string::npos || segs.back().empty())
            throw CaseError(where(node, source) + ": key '" + join(segs) +
                            "': names may not be empty or contain '.'");
        if (const toml::table* sub = node.as_table()) {
            check_leaves(*sub, segs, source);
        } else if (node.is_array() &&
                   !std::any_of(case_schema().begin(), case_schema().end(), [&](const KeySpec& s) {
                       return s.type == KeyType::NumberList && matches(s.path, segs);
                   })) {
            bool known = false;
            for (const KeySpec& s : case_schema())
                known = known || matches(s.path, segs);
            throw CaseError(where(node, source) + ": key '" + join(segs) +
                            "': " + (known ? "must not be a list" : "unknown key"));
        } else {
            bool known = false;
            for (const KeySpec& s : case_schema())
                known = known || matches(s.path, segs);
            if (!known) {
                // A table where the schema has a leaf, or a leaf nobody declared.
                std::string msg = where(node, source) + ": unknown key '" + join(segs) + "'";
                const std::string sug = suggestion(segs);
                if (!sug.empty()) msg += " (did you mean '" + sug + "'?)";
                msg += "; `--list-keys` prints every key";
                throw CaseError(msg);
            }
        }
        segs.pop_back();
    }
}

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

void apply_override(toml::table& root, const std::string& spec, Origins& o) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
        throw CaseError("--set '" + spec + "': expected KEY=VALUE, e.g. --set time.end=0.5");
    const std::string key = spec.substr(0, eq);
    const std::string text = spec.substr(eq + 1);
    const auto segs = split_path(key);
    bool known = false;
    for (const KeySpec& s : case_schema())
        known = known || matches(s.path, segs);
    if (!known) {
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
    toml::table holder;
    auto v = parse_value(text, holder);
    t->insert_or_assign(segs.back(), *v.node());
    o.sets[join(segs)] = spec;  // the last --set of a key wins, and is the one to name
}

/// remedies.preset (issue 4): fill the keys of a tested combination of remedies where the case
/// and the --set overrides leave them unset, before the defaults are filled, so that a key that
/// is set wins and the resolved case (the run's case.toml) lists every value the run used. The
/// remedies cure the weakly compressible scheme only: for the implicit solvers the preset
/// fills nothing (the Zhou case, which sets it, also runs them). Values that are not strings
/// are left for resolve() to report.
void apply_preset(toml::table& root, Origins& o) {
    const auto preset = root.at_path("remedies.preset").value<std::string>();
    if (!preset || *preset != "quiet") return;
    if (root.at_path("solver.method").value<std::string>().value_or("wcmps") != "wcmps") return;
    toml::table* r = root["remedies"].as_table();  // exists: it holds the preset
    const auto fill = [&o, r](toml::table& t, const char* key, auto value) {
        if (t.contains(key)) return;
        t.insert(key, value);
        o.preset.insert(std::string(&t == r ? "remedies." : "mps.") + key);
    };
    // The ensembles behind these values: docs/oscillations.md, "The quiet preset". The continuity
    // PND and its walls (delta-MPS, method.md §4.2) carry the pressure; shifting (§4.3) keeps the
    // kernel rate smooth; the corrected gradient (§3.3), applied where det M > 0.9 of its
    // lattice value, keeps the kinetic energy and H2 that the diffusion alone takes; the
    // symmetric gradient under it lowers the noise and the low-passed pressure error further.
    fill(*r, "pnd", std::string("continuity"));
    fill(*r, "shifting", 2.0);
    fill(*r, "corrected_gradient", true);
    fill(*r, "corrected_gradient_det_min", 0.9);
    fill(*r, "pnd_diffusion", 0.6);
    // The walls' continuity PND needs the continuity PND with its kernel rate and replaces the
    // fluid-read wall pressure: where the case chose otherwise, the preset leaves the walls.
    const bool continuity = r->at_path("pnd").value<std::string>().value_or("") == "continuity";
    const bool kernel_rate =
        r->at_path("pnd_rate").value<std::string>().value_or("kernel") == "kernel";
    const bool eos_walls =
        r->at_path("wall_pressure").value<std::string>().value_or("eos") == "eos";
    if (continuity && kernel_rate && eos_walls && r->at_path("pnd_walls").value_or(true)) {
        fill(*r, "pnd_walls", true);
        // The walls' own delta needs the fluid's diffusion sum (pnd_diffusion > 0).
        if (r->at_path("pnd_diffusion").value_or(0.0) > 0) fill(*r, "pnd_diffusion_walls", 1.0);
    }
    if (!root.contains("mps")) root.insert("mps", toml::table{});
    if (toml::table* m = root["mps"].as_table()) fill(*m, "gradient", std::string("symmetric"));
}

/// Resolve one key: check type and range, or fill the default. Returns false when the key is
/// optional and absent.
bool resolve_key(const KeySpec& spec, const std::string& path, toml::table& parent,
                 const std::string& leaf, const Origins& o) {
    toml::node* n = parent.get(leaf);
    if (!n) {
        if (spec.def.empty()) fail(o, {path}, "is required but missing");
        if (spec.def == "-") return false;
        toml::table d = toml::parse("v = " + std::string(spec.def));
        parent.insert(leaf, *d.get("v"));
        return true;
    }
    const std::string at = o.of({path});
    switch (spec.type) {
        case KeyType::Number: {
            double v = 0;
            if (auto* i = n->as_integer()) {
                v = static_cast<double>(i->get());
                parent.insert_or_assign(leaf, v);  // store as float from here on
            } else if (auto* f = n->as_floating_point()) {
                v = f->get();
            } else {
                fail_at(at, path, "must be a number (unit: " + std::string(spec.unit) + ")");
            }
            if (!std::isfinite(v)) fail_at(at, path, "must be finite");
            std::ostringstream got;
            got << v;
            if (spec.min_open ? !(v > spec.min) : !(v >= spec.min)) {
                std::ostringstream lim;
                lim << spec.min;
                fail_at(at, path,
                        std::string("must be ") + (spec.min_open ? "> " : ">= ") + lim.str() +
                            " (got " + got.str() + ")");
            }
            if (!(v <= spec.max)) {
                std::ostringstream lim;
                lim << spec.max;
                fail_at(at, path, "must be <= " + lim.str() + " (got " + got.str() + ")");
            }
            break;
        }
        case KeyType::Integer: {
            auto* i = n->as_integer();
            if (!i) fail_at(at, path, "must be an integer");
            const auto v = static_cast<double>(i->get());
            if (v < spec.min || v > spec.max) {
                std::ostringstream os;
                os << "must be in [" << spec.min << ", " << spec.max << "] (got " << i->get()
                   << ")";
                fail_at(at, path, os.str());
            }
            break;
        }
        case KeyType::Boolean:
            if (!n->is_boolean()) fail_at(at, path, "must be true or false");
            break;
        case KeyType::NumberList: {
            toml::array* arr = n->as_array();
            if (!arr) fail_at(at, path, "must be a list of numbers, e.g. [0.5, 1.0]");
            if (arr->size() > 1000) fail_at(at, path, "has more than 1000 entries");
            toml::array values;
            for (const toml::node& e : *arr) {
                double v = 0;
                if (auto* i = e.as_integer())
                    v = static_cast<double>(i->get());
                else if (auto* f = e.as_floating_point())
                    v = f->get();
                else
                    fail_at(at, path, "must be a list of numbers, e.g. [0.5, 1.0]");
                if (!std::isfinite(v) || v < spec.min || v > spec.max) {
                    std::ostringstream os;
                    os << "entries must be finite and >= " << spec.min << " (got " << v << ")";
                    fail_at(at, path, os.str());
                }
                values.push_back(v);
            }
            parent.insert_or_assign(leaf, std::move(values));
            break;
        }
        case KeyType::Text: {
            auto* s = n->as_string();
            if (!s) fail_at(at, path, "must be a string");
            if (!spec.choices.empty()) {
                std::string choices(spec.choices);
                std::vector<std::string> list;
                std::stringstream ss(choices);
                for (std::string item; std::getline(ss, item, '|');)
                    list.push_back(item);
                if (std::find(list.begin(), list.end(), s->get()) == list.end()) {
                    std::string allowed;
                    for (const auto& c : list)
                        allowed += (allowed.empty() ? "" : ", ") + c;
                    fail_at(at, path, "'" + s->get() + "' is not one of: " + allowed);
                }
            }
            break;
        }
    }
    return true;
}

/// Whether probes.<name>.<leaf> (table `t`, path `path`) is resolved for the probe's kind: the
/// kinds that do not use it refuse it (probe_key_uses()), those that need it require it.
bool probe_key_applies(const ProbeKeyUse& use, const toml::table& t, const std::string& probe,
                       const std::string& path, const Origins& o) {
    // kind and reference come first in the schema, so they are resolved (and checked) here.
    const std::string kind = t["kind"].value<std::string>().value_or("");
    const bool present = t.contains(use.key);
    const std::string users = std::string(use.required) +
                              (use.required.empty() || use.optional.empty() ? "" : "|") +
                              std::string(use.optional);
    if (!kind_in(users, kind)) {
        if (present)
            fail(o, {path, probe + ".kind"},
                 "has no effect on a " + kind + " probe (only " + kind_list(users) +
                     " probes use it): remove it");
        return false;
    }
    if (use.csv_reference_only) {
        const std::string ref = t["reference"].value<std::string>().value_or("");
        if (ref.empty() || ref == "shallow_water") {
            if (present)
                fail(o, {path, probe + ".reference"},
                     "scales the columns of a CSV reference, and " + probe +
                         ".reference names none: remove it");
            return false;
        }
    }
    if (!present && kind_in(use.required, kind))
        fail(o, {path, probe + ".kind"}, "is required for a " + kind + " probe");
    return true;
}

void resolve(toml::table& root, const Origins& o) {
    for (const KeySpec& spec : case_schema()) {
        const auto segs = split_path(spec.path);
        // Walk to the parent tables; a '*' segment expands over every named sub-table.
        std::vector<std::pair<toml::table*, std::vector<std::string>>> parents{{&root, {}}};
        for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
            std::vector<std::pair<toml::table*, std::vector<std::string>>> next;
            for (auto& [t, names] : parents) {
                if (segs[i] == "*") {
                    for (auto& [k, node] : *t) {
                        if (!node.is_table()) {
                            auto ns = names;
                            ns.emplace_back(k.str());
                            fail(o, {join(ns)}, "must be a table, e.g. [" + join(ns) + "]");
                        }
                        auto ns = names;
                        ns.emplace_back(k.str());
                        next.emplace_back(node.as_table(), ns);
                    }
                } else {
                    toml::node* n = t->get(segs[i]);
                    auto ns = names;
                    ns.push_back(segs[i]);
                    if (!n) {
                        // Optional sections: gate, water, probes, reference may be absent;
                        // other sections are created so that their defaults can be filled.
                        const bool optional_section =
                            segs[i] == "gate" || segs[i] == "water" || segs[i] == "probes";
                        if (optional_section) continue;
                        t->insert(segs[i], toml::table{});
                        n = t->get(segs[i]);
                    }
                    if (!n->is_table())
                        fail(o, {join(ns)}, "must be a table, e.g. [" + join(ns) + "]");
                    next.emplace_back(n->as_table(), ns);
                }
            }
            parents = std::move(next);
        }
        const ProbeKeyUse* use =
            segs.size() == 3 && segs[0] == "probes" ? probe_key_use(segs[2]) : nullptr;
        for (auto& [t, names] : parents) {
            auto full = names;
            full.push_back(segs.back());
            if (use && !probe_key_applies(*use, *t, join(names), join(full), o)) continue;
            resolve_key(spec, join(full), *t, segs.back(), o);
        }
    }
}

double real_at(const toml::table& t, std::string_view path) {
    return t.at_path(path).value<double>().value();
}
bool bool_at(const toml::table& t, std::string_view path) {
    return t.at_path(path).value<bool>().value();
}
std::string str_at(const toml::table& t, std::string_view path) {
    return t.at_path(path).value<std::string>().value();
}
std::int64_t int_at(const toml::table& t, std::string_view path) {
    return t.at_path(path).value<std::int64_t>().value();
}

CaseConfig build(const toml::table& t, const Origins& o) {
    CaseConfig c;
    c.name = str_at(t, "case.name");
    if (c.name.empty() || c.name.find_first_of("/\\ ") != std::string::npos)
        fail(o, {"case.name"}, "must be a non-empty name without '/', '\\' or spaces");
    c.description = str_at(t, "case.description");
    c.tank.length = real_at(t, "tank.length");
    c.tank.height = real_at(t, "tank.height");
    c.tank.right = str_at(t, "tank.right") == "outflow" ? EndKind::Outflow : EndKind::Wall;
    c.tank.truncate = bool_at(t, "tank.truncate");
    c.spacing = real_at(t, "particles.spacing");
    c.hydrostatic_init = bool_at(t, "particles.hydrostatic");
    c.rho0 = real_at(t, "physics.density");
    c.nu = real_at(t, "physics.viscosity");
    c.g = real_at(t, "physics.gravity");
    if (auto v = t.at_path("eos.sound_speed").value<double>()) c.sound_speed = *v;
    c.gamma = real_at(t, "eos.gamma");
    c.mps.re = real_at(t, "mps.re");
    c.mps.beta = real_at(t, "mps.beta");
    const std::string grad = str_at(t, "mps.gradient");
    using GF = kernels::GradientForm;
    c.mps.gradient = grad == "plain"       ? GF::Plain
                     : grad == "min"       ? GF::MinI
                     : grad == "symmetric" ? GF::Symmetric
                     : grad == "pnd"       ? GF::PndWeighted
                     : grad == "cmps_i"    ? GF::CmpsI
                                           : GF::Cmps;
    c.mps.theta = real_at(t, "mps.theta");
    c.mps.clip_negative = bool_at(t, "mps.clip_negative");
    c.mps.collision = bool_at(t, "mps.collision");
    c.mps.collision_distance = real_at(t, "mps.collision_distance");
    c.mps.collision_restitution = real_at(t, "mps.collision_restitution");
    c.walls.layers = static_cast<int>(int_at(t, "walls.layers"));
    const std::string dp = str_at(t, "walls.dummy_pressure");
    c.walls.dummy_pressure = dp == "eos"    ? DummyPressure::Eos
                             : dp == "none" ? DummyPressure::None
                                            : DummyPressure::Wall;
    c.remedies.pnd_continuity = str_at(t, "remedies.pnd") == "continuity";
    c.remedies.pnd_kernel_rate = str_at(t, "remedies.pnd_rate") == "kernel";
    c.remedies.pnd_diffusion_gradient =
        str_at(t, "remedies.pnd_diffusion_correction") == "gradient";
    c.remedies.pnd_walls = bool_at(t, "remedies.pnd_walls");
    if (c.remedies.pnd_walls && (!c.remedies.pnd_continuity || !c.remedies.pnd_kernel_rate))
        fail(o, {"remedies.pnd_walls", "remedies.pnd", "remedies.pnd_rate"},
             "needs remedies.pnd = \"continuity\" and remedies.pnd_rate = \"kernel\"");
    c.remedies.wall_pressure_fluid = str_at(t, "remedies.wall_pressure") == "fluid";
    if (c.remedies.wall_pressure_fluid && c.remedies.pnd_walls)
        fail(o, {"remedies.wall_pressure", "remedies.pnd_walls"},
             "\"fluid\" replaces the wall-layer pressure that remedies.pnd_walls = true gives; "
             "choose one");
    c.remedies.pnd_diffusion = real_at(t, "remedies.pnd_diffusion");
    c.remedies.pnd_diffusion_walls = c.remedies.pnd_diffusion;
    if (auto v = t.at_path("remedies.pnd_diffusion_walls").value<double>()) {
        if (!c.remedies.pnd_walls)
            fail(o, {"remedies.pnd_diffusion_walls", "remedies.pnd_walls"},
                 "needs remedies.pnd_walls = true");
        if (c.remedies.pnd_diffusion <= 0 && *v > 0)
            fail(o, {"remedies.pnd_diffusion_walls", "remedies.pnd_diffusion"},
                 "needs remedies.pnd_diffusion > 0 (the walls' diffusion sum is computed with the "
                 "fluid's)");
        c.remedies.pnd_diffusion_walls = *v;
    }
    c.remedies.shifting = real_at(t, "remedies.shifting");
    c.remedies.corrected_gradient = bool_at(t, "remedies.corrected_gradient");
    c.remedies.corrected_gradient_det_min = real_at(t, "remedies.corrected_gradient_det_min");
    c.remedies.pressure_smoothing = real_at(t, "remedies.pressure_smoothing");
    c.remedies.artificial_viscosity = real_at(t, "remedies.artificial_viscosity");
    c.remedies.av_compressive_only =
        str_at(t, "remedies.artificial_viscosity_pairs") == "approaching";
    c.remedies.dpc = real_at(t, "remedies.dpc");
    c.remedies.dpc_distance = real_at(t, "remedies.dpc_distance");
    c.remedies.bulk_viscosity = real_at(t, "remedies.bulk_viscosity");
    const std::string method = str_at(t, "solver.method");
    c.method = method == "mps" ? Method::Mps : method == "iisph" ? Method::Iisph : Method::Wcmps;
    const std::string src = str_at(t, "implicit_mps.source");
    c.implicit_mps.source = src == "mixed"    ? PpeSource::Mixed
                            : src == "hs"     ? PpeSource::Hs
                            : src == "hs_ecs" ? PpeSource::HsEcs
                                              : PpeSource::Pnd;
    c.implicit_mps.laplacian =
        str_at(t, "implicit_mps.laplacian") == "hl" ? PpeLaplacian::Hl : PpeLaplacian::Standard;
    c.implicit_mps.cubic_weight = str_at(t, "implicit_mps.weight") == "cubic";
    c.implicit_mps.re_density = real_at(t, "implicit_mps.re_density");
    c.implicit_mps.re_laplacian = real_at(t, "implicit_mps.re_laplacian");
    if (c.implicit_mps.re_laplacian < c.implicit_mps.re_density)
        fail(o, {"implicit_mps.re_laplacian", "implicit_mps.re_density"},
             "must be at least implicit_mps.re_density (the cell list is sized for the larger)");
    c.implicit_mps.tolerance = real_at(t, "implicit_mps.tolerance");
    c.implicit_mps.max_iterations = static_cast<int>(int_at(t, "implicit_mps.max_iterations"));
    c.implicit_mps.compressibility = real_at(t, "implicit_mps.compressibility");
    c.implicit_mps.gamma_r = real_at(t, "implicit_mps.gamma_r");
    c.implicit_mps.incomplete_cholesky = str_at(t, "implicit_mps.preconditioner") == "ic";
    c.iisph.eta = real_at(t, "iisph.eta");
    c.iisph.omega = real_at(t, "iisph.omega");
    c.iisph.xsph = real_at(t, "iisph.xsph");
    c.iisph.absolute_error = str_at(t, "iisph.error_measure") == "absolute";
    c.iisph.warm_start = real_at(t, "iisph.warm_start");
    c.iisph.min_iterations = static_cast<int>(int_at(t, "iisph.min_iterations"));
    c.iisph.max_iterations = static_cast<int>(int_at(t, "iisph.max_iterations"));
    c.iisph.retries = static_cast<int>(int_at(t, "iisph.retries"));
    if (c.iisph.min_iterations > c.iisph.max_iterations)
        fail(o, {"iisph.min_iterations", "iisph.max_iterations"},
             "must not exceed iisph.max_iterations");
    c.iisph.h = real_at(t, "iisph.smoothing_length");
    c.iisph.lattice_volume = str_at(t, "iisph.boundary_volume") == "lattice";
    if (c.method != Method::Wcmps) {
        // The remedies of method.md §4 are cures of the weakly compressible scheme; the implicit
        // methods have no equation of state for them to act on.
        const char* on = c.remedies.pnd_continuity             ? "remedies.pnd"
                         : c.remedies.shifting > 0             ? "remedies.shifting"
                         : c.remedies.corrected_gradient       ? "remedies.corrected_gradient"
                         : c.remedies.pressure_smoothing > 0   ? "remedies.pressure_smoothing"
                         : c.remedies.artificial_viscosity > 0 ? "remedies.artificial_viscosity"
                         : c.remedies.dpc > 0                  ? "remedies.dpc"
                         : c.remedies.bulk_viscosity > 0       ? "remedies.bulk_viscosity"
                         : c.remedies.wall_pressure_fluid      ? "remedies.wall_pressure"
                                                               : nullptr;
        if (on)
            fail(o, {on, "solver.method"},
                 "applies to solver.method = \"wcmps\" only (set it to its default)");
    }
    c.sps.enabled = bool_at(t, "sps.enabled");
    c.sps.cs = real_at(t, "sps.cs");
    c.sps.nut_gradient_all = str_at(t, "sps.nut_gradient") == "all";
    c.t_end = real_at(t, "time.end");
    c.courant = real_at(t, "time.courant");
    c.dt_max = real_at(t, "time.dt_max");
    if (c.method == Method::Wcmps && c.remedies.pnd_continuity) {
        // The PND diffusion is explicit: n_i += dt delta l0 c0 (2d/(lambda n0)) sum (n_j - n_i)
        // w_ij. With dt <= C l0 / c0 (method.md §1.8) the weight of n_i in one step is at most
        // delta C 2d l0^2 / lambda (a full support); its highest lattice mode is amplified
        // beyond 1 somewhat above 1 (still tank, re = 4 l0: stable at 1.52, blown up at 1.76).
        // So a delta that would reach 1 at this Courant number is refused.
        const kernels::CubicWeight w(c.mps.re * c.spacing);
        const auto lat = kernels::square_lattice_constants(w, c.spacing);
        const double per_delta = c.courant * 2 * kDim * c.spacing * c.spacing / lat.lambda;
        for (const auto& [key, delta] :
             {std::pair<const char*, double>{"remedies.pnd_diffusion", c.remedies.pnd_diffusion},
              {"remedies.pnd_diffusion_walls",
               c.remedies.pnd_walls ? c.remedies.pnd_diffusion_walls : 0.0}})
            if (delta * per_delta > 1)
                fail(o, {key, "time.courant"},
                     "= " + fmt_number(delta) +
                         " makes the explicit PND diffusion unstable at "
                         "time.courant = " +
                         fmt_number(c.courant) + " (delta C 2d l0^2/lambda = " +
                         fmt_number(delta * per_delta) + " > 1): lower it below " +
                         fmt_number(1 / per_delta) + " or lower time.courant");
    }
    c.snapshots = bool_at(t, "output.snapshots");
    c.checkpoint_steps = static_cast<long>(int_at(t, "output.checkpoint_steps"));
    c.checkpoint_wall_interval = real_at(t, "output.checkpoint_wall_interval");
    c.snapshot_interval = real_at(t, "output.snapshot_interval");
    c.probe_interval = real_at(t, "output.probe_interval");
    if (auto v = t.at_path("limits.max_memory").value<double>()) c.max_memory = *v;
    c.max_density_error = real_at(t, "limits.max_density_error");
    c.max_lost_particles = static_cast<int>(int_at(t, "limits.max_lost_particles"));
    c.reference_time_origin = real_at(t, "reference.time_origin");
    c.reference_lowpass_hz = real_at(t, "reference.lowpass_hz");
    for (const toml::node& e : *t.at_path("oscillation.cutoffs_hz").as_array())
        c.osc_cutoffs_hz.push_back(e.value<double>().value());
    for (const toml::node& e : *t.at_path("oscillation.window").as_array())
        c.osc_window.push_back(e.value<double>().value());
    if (!c.osc_window.empty() && (c.osc_window.size() != 2 || !(c.osc_window[1] > c.osc_window[0])))
        fail(o, {"oscillation.window"}, "must be empty or [t0, t1] with t1 > t0");
    for (const double fc : c.osc_cutoffs_hz)
        if (!(fc > 0) || !(fc < 0.45 / c.probe_interval))
            fail(o, {"oscillation.cutoffs_hz", "output.probe_interval"},
                 "entries must lie in (0, 0.45 / output.probe_interval) Hz (sampling of the "
                 "probes)");
    c.osc_spatial = bool_at(t, "oscillation.spatial");
    c.osc_hydrostatic = bool_at(t, "oscillation.hydrostatic");
    if (auto v = t.at_path("reference.t_max").value<double>()) c.reference_t_max = *v;

    const Real l0 = c.spacing;
    const Real L = c.tank.length, H = c.tank.height;
    auto ratio_check = [&](Real extent, std::string_view key) {
        if (extent / l0 > 2.0e5)
            fail(o, {std::string(key), "particles.spacing"},
                 "is more than 200000 particle spacings: reduce it or coarsen "
                 "particles.spacing");
    };
    ratio_check(L, "tank.length");
    ratio_check(H, "tank.height");

    if (const toml::table* w = t["water"].as_table()) {
        for (const auto& [k, node] : *w) {
            const toml::table& b = *node.as_table();
            const std::string key = "water." + std::string(k.str());
            WaterBlock blk{std::string(k.str()), real_at(b, "x_min"), real_at(b, "x_max"),
                           real_at(b, "y_min"), real_at(b, "y_max")};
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
            // The scene gives a block round(extent / l0) lattice columns and rows. Below a free
            // surface the number density of the two outer layers falls short of beta n0 (at
            // re = 4 l0 on the lattice: 0.63 n0 and 0.91 n0, then 0.99 n0), so they are
            // free-surface particles with p = 0, and only from the fourth layer (re/l0) on has
            // a particle the full kernel support. A block of fewer layers is all surface: no
            // pressure, no interior (a film of 2 layers slides as loose particles).
            for (const bool across : {true, false}) {
                const Real extent = across ? blk.x_max - blk.x_min : blk.y_max - blk.y_min;
                const long long layers = std::llround(extent / l0);
                if (layers >= kMinBlockLayers) continue;
                const std::string lo = key + (across ? ".x_min" : ".y_min");
                const std::string hi = key + (across ? ".x_max" : ".y_max");
                fail(o, {hi, lo, "particles.spacing"},
                     "is " + std::to_string(layers) + " particle spacings " +
                         (across ? "wide" : "high") + " (" + fmt_number(extent) +
                         " m at particles.spacing = " + fmt_number(l0) +
                         " m); a water block needs at least 4 in x and in y, the kernel radius "
                         "re = 4 l0: below a free surface the two outer layers are free-surface "
                         "particles (n* < beta n0, p = 0), so a thinner block has no layer with "
                         "the full kernel support. Use particles.spacing <= " +
                         fmt_floor(extent / (kMinBlockLayers - 0.5)) + " m",
                     key);
            }
            c.water.push_back(blk);
        }
    }
    if (c.water.empty()) fail(o, {"water"}, "at least one [water.<name>] block is required");
    {
        // The tallest column drives the flow (its height H sets the dam-break speed 2 sqrt(g H)
        // and c0): at 8 layers (2 re) 5 of them have the full kernel support below the two
        // free-surface layers and carry its hydrostatic pressure; a column of a handful of
        // particles has no interior and its collapse is a heap of surface particles.
        const WaterBlock* tallest = &c.water.front();
        for (const WaterBlock& b : c.water)
            if (b.y_max - b.y_min > tallest->y_max - tallest->y_min) tallest = &b;
        const Real h = tallest->y_max - tallest->y_min;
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
    // Blocks may touch but not overlap (issue 22). The scene gives each block its own lattice,
    // compressed for its own depth (particles.hydrostatic), and skips the points of a block that
    // fall inside one whose name sorts before it (TOML tables are read in name order): in an
    // overlap the rows of the two lattices meet at a seam 0.5 to 1.5 l0 apart, the hydrostatic
    // start is that of the wrong depth, and a layer drawn under the reservoir is not read as
    // the downstream layer of the shallow-water reference (which starts at the dam). Touching
    // blocks (cases/janosi_2004: reservoir and downstream layer at x = 0.38 m) are the way to
    // build such scenes.
    for (std::size_t i = 0; i < c.water.size(); ++i)
        for (std::size_t j = i + 1; j < c.water.size(); ++j) {
            const WaterBlock& a = c.water[i];
            const WaterBlock& b = c.water[j];
            const Real x0 = std::max(a.x_min, b.x_min), x1 = std::min(a.x_max, b.x_max);
            const Real y0 = std::max(a.y_min, b.y_min), y1 = std::min(a.y_max, b.y_max);
            const Real tol = 1e-6 * l0;  // shared edges written as the same number agree
            if (x1 - x0 > tol && y1 - y0 > tol)
                fail(o, {"water." + b.name, "water." + a.name},
                     "overlaps water." + a.name + " on x = " + fmt_number(x0) + ".." +
                         fmt_number(x1) + " m, y = " + fmt_number(y0) + ".." + fmt_number(y1) +
                         " m; water blocks may touch but not overlap (each is built on its own "
                         "lattice, compressed for its own depth): let them share an edge, e.g. "
                         "a downstream layer starting at the x_max of the reservoir");
        }

    if (const toml::table* g = t["gate"].as_table()) {
        c.gate.enabled = true;
        for (const char* req : {"x", "height", "lift_speed"})
            if (!g->get(req))
                fail(o, {std::string("gate.") + req}, "is required when [gate] is given");
        c.gate.x = real_at(*g, "x");
        c.gate.height = real_at(*g, "height");
        c.gate.lift_speed = real_at(*g, "lift_speed");
        c.gate.lift_start = real_at(*g, "lift_start");
        c.gate.instant = bool_at(*g, "instant");
        if (c.gate.x >= L) fail(o, {"gate.x", "tank.length"}, "lies outside the tank");
        if (c.gate.height > H + 1e-12)
            fail(o, {"gate.height", "tank.height"}, "exceeds tank.height");
    }

    if (const toml::table* p = t["probes"].as_table()) {
        for (const auto& [k, node] : *p) {
            const toml::table& b = *node.as_table();
            const std::string key = "probes." + std::string(k.str());
            ProbeConfig pc;
            pc.name = std::string(k.str());
            const std::string kind = str_at(b, "kind");
            pc.kind = kind == "wall_pressure"      ? ProbeKind::WallPressure
                      : kind == "front"            ? ProbeKind::Front
                      : kind == "column_height"    ? ProbeKind::ColumnHeight
                      : kind == "bore"             ? ProbeKind::Bore
                      : kind == "surface_profile"  ? ProbeKind::SurfaceProfile
                      : kind == "velocity_profile" ? ProbeKind::VelocityProfile
                                                   : ProbeKind::Depth;
            if (const toml::array* ts = b["times"].as_array())
                for (const toml::node& e : *ts)
                    pc.times.push_back(e.value<double>().value());
            std::sort(pc.times.begin(), pc.times.end());
            if (auto v = b["x_min"].value<double>()) pc.x_min = *v;
            pc.x_max = b["x_max"].value<double>().value_or(-1.0);
            if (auto v = b["threshold"].value<double>()) pc.threshold = *v;
            // Which keys a kind requires or refuses was settled by resolve() (probe_key_uses());
            // a key the kind does not use is absent here, and keeps its ProbeConfig default.
            for (const double tk : pc.times)
                if (tk > c.t_end) fail(o, {key + ".times", "time.end"}, "lies beyond time.end");
            if (pc.kind == ProbeKind::VelocityProfile) {
                pc.x = real_at(b, "x");
                if (pc.x < 0 || pc.x > L) fail(o, {key + ".x"}, "lies outside the tank");
            }
            const std::string reference = b["reference"].value_or(std::string());
            if (reference == "shallow_water" &&
                !(pc.kind == ProbeKind::Front || pc.kind == ProbeKind::Bore || pc.is_profile()))
                fail(o, {key + ".reference", key + ".kind"},
                     "\"shallow_water\" applies to front, bore and profile probes");
            if (!reference.empty() && reference != "shallow_water" && pc.is_profile())
                fail(o, {key + ".reference", key + ".kind"},
                     "a " + kind +
                         " is compared with \"shallow_water\" only (a CSV reference would not "
                         "be read)");
            pc.width = b["width"].value_or(0.0);
            pc.wall =
                b["wall"].value_or(std::string()) == "left" ? WallSide::Left : WallSide::Right;
            pc.method = b["method"].value_or(std::string()) == "surface" ? DepthMethod::Surface
                                                                         : DepthMethod::Volume;
            pc.source = b["source"].value_or(std::string()) == "fluid" ? PressureSource::Fluid
                                                                       : PressureSource::Wall;
            pc.reference = reference;
            pc.peer_file = b["peer_file"].value_or(std::string());
            pc.reference_t_scale = b["reference_t_scale"].value_or(1.0);
            pc.reference_value_scale = b["reference_value_scale"].value_or(1.0);
            if (pc.kind == ProbeKind::Depth) {
                pc.x = real_at(b, "x");
                if (pc.x < 0 || pc.x > L) fail(o, {key + ".x"}, "lies outside the tank");
            }
            if (pc.kind == ProbeKind::WallPressure) {
                pc.y = real_at(b, "y");
                pc.diameter = real_at(b, "diameter");
                if (pc.y < 0 || pc.y > H) fail(o, {key + ".y"}, "lies outside the wall");
                if (pc.wall == WallSide::Right && c.tank.right == EndKind::Outflow)
                    fail(o, {key + ".wall", "tank.right"},
                         "the right end is an outflow, not a wall");
            }
            c.probes.push_back(pc);
        }
    }
    return c;
}

/// Cases resolved before issue 22 (a checkpoint's case, a run's case.toml, --print-case) list
/// every probe key the resolver filled, at its default, whatever the probe's kind: times, width,
/// wall, method, source, reference, peer_file and the two scales. A probe table that holds all
/// nine is read as it was meant: of those, the keys its kind does not use and that still hold
/// the value that resolver filled are dropped (any other such key is an error, as in any case).
/// So checkpoints and resolved cases of that time still load, and restart_signature() finds
/// them equal to their case file.
void drop_legacy_probe_defaults(toml::table& root) {
    toml::table* probes = root["probes"].as_table();
    if (!probes) return;
    static constexpr std::array<std::string_view, 9> kFilled{"times",
                                                             "width",
                                                             "wall",
                                                             "method",
                                                             "source",
                                                             "reference",
                                                             "peer_file",
                                                             "reference_t_scale",
                                                             "reference_value_scale"};
    for (auto& [name, node] : *probes) {
        toml::table* t = node.as_table();
        if (!t || !std::all_of(kFilled.begin(), kFilled.end(),
                               [t](std::string_view k) { return t->contains(k); }))
            continue;
        const auto kind = (*t)["kind"].value<std::string>();
        if (!kind) continue;
        const std::string ref = (*t)["reference"].value_or(std::string());
        const bool csv = !ref.empty() && ref != "shallow_water";
        const auto old_default = [t](std::string_view k) {
            const toml::node& n = *t->get(k);
            if (k == "times") return n.is_array() && n.as_array()->empty();
            if (k == "width") return n.value<double>() == 0.0;
            if (k == "wall") return n.value<std::string>() == "right";
            if (k == "method") return n.value<std::string>() == "volume";
            if (k == "source") return n.value<std::string>() == "wall";
            if (k == "reference" || k == "peer_file") return n.value<std::string>() == "";
            return n.value<double>() == 1.0;  // the scales
        };
        for (const std::string_view k : kFilled) {
            const ProbeKeyUse& use = *probe_key_use(k);
            const bool used = (kind_in(use.required, *kind) || kind_in(use.optional, *kind)) &&
                              (!use.csv_reference_only || csv);
            if (!used && old_default(k)) t->erase(k);
        }
    }
}

/// The reference files of the probes (issue 22), read at load with the reader of the errors
/// (validation::read_reference: a header line, then time, value rows, at least two, time
/// increasing strictly), so that a missing or malformed file is refused before the run, naming
/// the file and its line, instead of becoming an "error" entry of summary.json after it. The
/// peers' files of a probe (peers/*/<peer_file>, which tools/plot_run.py plots with
/// np.loadtxt, t in s and the value in SI units) pass the same checks, and at least one must
/// exist. When the case folder itself is gone (the folder a checkpoint or the embedded case
/// names, moved or deleted since) nothing can be checked, and the run must still be able to
/// continue: the loader then warns and drops those references, so that the probes get no
/// errors and no reference in the plots.
void check_references(CaseConfig& c, const Origins& o) {
    namespace fs = std::filesystem;
    // Only a regular file of sensible size is read: a device or a FIFO named by mistake (or by
    // the fuzzer, tests/fuzz) would block the load or fill the memory. A measured series of
    // 10^6 rows is 30 MB.
    constexpr std::uintmax_t kMaxBytes = 64u << 20;
    const auto readable = [&o](const fs::path& f, const std::string& key) {
        std::error_code e;
        if (!fs::exists(f, e)) return;  // read_reference says "cannot open"
        if (!fs::is_regular_file(f, e)) fail(o, {key}, f.string() + ": not a regular file");
        if (fs::file_size(f, e) > kMaxBytes)
            fail(o, {key}, f.string() + ": larger than 64 MiB, not a reference series");
    };
    const fs::path dir = c.case_dir.empty() ? fs::path(".") : fs::path(c.case_dir);
    std::error_code ec;
    const bool folder = fs::is_directory(dir, ec);
    std::string dropped;
    for (ProbeConfig& p : c.probes) {
        const std::string key = "probes." + p.name;
        const bool csv = !p.reference.empty() && p.reference != "shallow_water";
        if (!folder) {
            if (csv) dropped += (dropped.empty() ? "" : ", ") + key + ".reference";
            if (!p.peer_file.empty()) dropped += (dropped.empty() ? "" : ", ") + key + ".peer_file";
            if (csv) p.reference.clear();
            p.peer_file.clear();
            continue;
        }
        if (csv) {
            readable(dir / p.reference, key + ".reference");
            try {
                validation::read_reference((dir / p.reference).string(), p.reference_t_scale,
                                           p.reference_value_scale, c.reference_time_origin);
            } catch (const std::runtime_error& e) {
                fail(o, {key + ".reference"}, e.what());
            }
        }
        if (!p.peer_file.empty()) {
            const fs::path peers = dir / "peers";
            std::vector<fs::path> files;  // as plot_run.py's glob peers/*/<peer_file>
            try {
                if (fs::is_directory(peers, ec))
                    for (const auto& e : fs::directory_iterator(peers, ec))
                        if (e.is_directory(ec) && !e.path().filename().string().starts_with(".") &&
                            fs::exists(e.path() / p.peer_file, ec))
                            files.push_back(e.path() / p.peer_file);
            } catch (const fs::filesystem_error& e) {
                fail(o, {key + ".peer_file"}, e.what());
            }
            std::sort(files.begin(), files.end());
            if (files.empty())
                fail(o, {key + ".peer_file"},
                     "no folder of " + peers.string() + " holds a file " + p.peer_file);
            for (const fs::path& f : files) {
                readable(f, key + ".peer_file");
                try {
                    validation::read_reference(f.string(), 1, 1, 0);
                } catch (const std::runtime_error& e) {
                    fail(o, {key + ".peer_file"}, e.what());
                }
            }
        }
    }
    if (!dropped.empty())
        c.warnings.push_back(o.source + ": the case folder " + dir.string() +
                             " no longer exists: " + dropped +
                             " not read (those probes get no errors in summary.json and no "
                             "reference in the plots; the run itself is not affected)");
}

// ---- The resolved case as TOML text -------------------------------------------------------
// toml++ prints a double with 17 significant digits (0.05 as 0.050000000000000003); a case is
// printed here with the shortest text that reads back to the same double (std::to_chars), in
// toml++'s layout (tables in name order, a table's keys before its sub-tables).

std::string toml_string(std::string_view s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto u = static_cast<unsigned char>(ch);
        switch (ch) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\b':
                out += "\\b";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\f':
                out += "\\f";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                if (u < 0x20 || u == 0x7f) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(u));
                    out += buf;
                } else {
                    out += ch;  // UTF-8 passes as is (toml++ has checked it)
                }
        }
    }
    return out + "\"";
}

std::string toml_key(std::string_view k) {
    const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char ch) {
        return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
               ch == '_' || ch == '-';
    });
    return bare ? std::string(k) : toml_string(k);
}

/// The shortest text that reads back to `v`, as a TOML float (1000 is written 1000.0).
std::string toml_float(double v) {
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v < 0 ? "-inf" : "inf");
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    std::string s(buf.data(), r.ptr);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

std::string toml_value(const toml::node& n) {
    if (const auto* s = n.as_string()) return toml_string(s->get());
    if (const auto* f = n.as_floating_point()) return toml_float(f->get());
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k)
            out += (k ? ", " : "") + toml_value(*a->get(k));
        return out + "]";
    }
    std::ostringstream os;  // no other type passes resolve(); print it as toml++ does
    n.visit([&os](const auto& v) { os << v; });
    return os.str();
}

void format_table(std::ostream& os, const toml::table& t, const std::string& path, bool& first) {
    bool leaves = false, subs = false;
    for (const auto& [k, n] : t)
        (n.is_table() ? subs : leaves) = true;
    if (leaves || (!subs && !path.empty())) {
        if (!first) os << "\n";
        first = false;
        if (!path.empty()) os << "[" << path << "]\n";
        for (const auto& [k, n] : t)
            if (!n.is_table()) os << toml_key(k.str()) << " = " << toml_value(n) << "\n";
    }
    for (const auto& [k, n] : t)
        if (const toml::table* sub = n.as_table())
            format_table(os, *sub,
                         path.empty() ? toml_key(k.str()) : path + "." + toml_key(k.str()), first);
}

std::string format_case(const toml::table& root) {
    std::ostringstream os;
    bool first = true;
    format_table(os, root, "", first);
    return os.str();
}

}  // namespace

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
    apply_preset(root, o);
    resolve(root, o);
    CaseConfig c = build(root, o);
    c.source_path = std::string(source);
    c.case_dir = std::move(case_dir);
    check_references(c, o);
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
