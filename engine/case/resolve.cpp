// SPDX-License-Identifier: MIT
// resolve(): every key's type and range checked against the schema, the defaults filled, the
// probe keys refused or required by the probe's kind; and the legacy probe keys dropped.
#include "engine/case/loader_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace wcmps::case_detail {

namespace {

void resolve_number(const KeySpec& spec, const std::string& path, toml::table& parent,
                    const std::string& leaf, toml::node& n, const std::string& at) {
    double v = 0;
    if (auto* i = n.as_integer()) {
        v = static_cast<double>(i->get());
        parent.insert_or_assign(leaf, v);  // store as float from here on
    } else if (auto* f = n.as_floating_point()) {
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
                std::string("must be ") + (spec.min_open ? "> " : ">= ") + lim.str() + " (got " +
                    got.str() + ")");
    }
    if (!(v <= spec.max)) {
        std::ostringstream lim;
        lim << spec.max;
        fail_at(at, path, "must be <= " + lim.str() + " (got " + got.str() + ")");
    }
}

void resolve_integer(const KeySpec& spec, const std::string& path, const toml::node& n,
                     const std::string& at) {
    const auto* i = n.as_integer();
    if (!i) fail_at(at, path, "must be an integer");
    const auto v = static_cast<double>(i->get());
    if (v < spec.min || v > spec.max) {
        std::ostringstream os;
        os << "must be in [" << spec.min << ", " << spec.max << "] (got " << i->get() << ")";
        fail_at(at, path, os.str());
    }
}

/// The number a TOML integer or float holds, as a double; false for any other value.
bool number_of(const toml::node& n, double& v) {
    if (auto* i = n.as_integer()) {
        v = static_cast<double>(i->get());
        return true;
    }
    if (auto* f = n.as_floating_point()) {
        v = f->get();
        return true;
    }
    return false;
}

void resolve_list(const KeySpec& spec, const std::string& path, toml::table& parent,
                  const std::string& leaf, toml::node& n, const std::string& at) {
    toml::array* arr = n.as_array();
    if (!arr) fail_at(at, path, "must be a list of numbers, e.g. [0.5, 1.0]");
    if (arr->size() > 1000) fail_at(at, path, "has more than 1000 entries");
    toml::array values;
    for (const toml::node& e : *arr) {
        double v = 0;
        if (!number_of(e, v)) fail_at(at, path, "must be a list of numbers, e.g. [0.5, 1.0]");
        if (!std::isfinite(v) || v < spec.min || v > spec.max) {
            std::ostringstream os;
            os << "entries must be finite and >= " << spec.min << " (got " << v << ")";
            fail_at(at, path, os.str());
        }
        values.push_back(v);
    }
    parent.insert_or_assign(leaf, std::move(values));
}

/// A point [x, y] of finite numbers (stored as floats), or "" with the reason.
std::string point_of(const toml::node& n, toml::array& out) {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2) return "a point must be [x, y]";
    for (const toml::node& e : *a) {
        double v = 0;
        if (!number_of(e, v)) return "a point must be [x, y] of numbers";
        if (!std::isfinite(v)) return "coordinates must be finite";
        out.push_back(v);
    }
    return "";
}

/// Point ([x, y]), Points ([[x, y], ...]) and PointLists ([[[x, y], ...], ...]) in metres.
void resolve_points(KeyType type, const std::string& path, toml::table& parent,
                    const std::string& leaf, toml::node& n, const std::string& at) {
    const char* form = type == KeyType::Point    ? "[x, y]"
                       : type == KeyType::Points ? "a list of points [[x, y], ...]"
                                                 : "a list of point lists [[[x, y], ...], ...]";
    constexpr std::size_t kMaxPoints = 100000;
    const auto points = [&](const toml::node& list, toml::array& out) {
        const toml::array* a = list.as_array();
        if (!a) fail_at(at, path, std::string("must be ") + form);
        if (a->size() > kMaxPoints) fail_at(at, path, "has more than 100000 points");
        for (std::size_t k = 0; k < a->size(); ++k) {
            toml::array p;
            const std::string why = point_of(*a->get(k), p);
            if (!why.empty())
                fail_at(
                    at, path,
                    "point " + std::to_string(k + 1) + ": " + why + " (the key is " + form + ")");
            out.push_back(std::move(p));
        }
    };
    toml::array value;
    if (type == KeyType::Point) {
        const std::string why = point_of(n, value);
        if (!why.empty()) fail_at(at, path, "must be [x, y] (" + why + ")");
    } else if (type == KeyType::Points) {
        points(n, value);
    } else {
        const toml::array* a = n.as_array();
        if (!a) fail_at(at, path, std::string("must be ") + form);
        for (const toml::node& e : *a) {
            toml::array ring;
            points(e, ring);
            value.push_back(std::move(ring));
        }
    }
    parent.insert_or_assign(leaf, std::move(value));
}

void resolve_text_list(const std::string& path, const toml::node& n, const std::string& at) {
    const toml::array* a = n.as_array();
    if (!a) fail_at(at, path, "must be a list of names, e.g. [\"a\", \"b\"]");
    for (const toml::node& e : *a)
        if (!e.is_string()) fail_at(at, path, "must be a list of names, e.g. [\"a\", \"b\"]");
}

void resolve_text(const KeySpec& spec, const std::string& path, const toml::node& n,
                  const std::string& at) {
    const auto* s = n.as_string();
    if (!s) fail_at(at, path, "must be a string");
    if (spec.choices.empty() ||
        std::find(spec.choices.begin(), spec.choices.end(), s->get()) != spec.choices.end())
        return;
    std::string allowed;
    for (const std::string_view c : spec.choices)
        allowed += (allowed.empty() ? "" : ", ") + std::string(c);
    fail_at(at, path, "'" + s->get() + "' is not one of: " + allowed);
}

/// Resolve one key: check type and range, or fill the default.
void resolve_key(const KeySpec& spec, const std::string& path, toml::table& parent,
                 const std::string& leaf, const Origins& o) {
    toml::node* n = parent.get(leaf);
    if (!n) {
        if (spec.def.empty()) fail(o, {path}, "is required but missing");
        if (spec.def == "-") return;
        toml::table d = toml::parse("v = " + std::string(spec.def));
        parent.insert(leaf, *d.get("v"));
        return;
    }
    const std::string at = o.of({path});
    switch (spec.type) {
        case KeyType::Number:
            resolve_number(spec, path, parent, leaf, *n, at);
            break;
        case KeyType::Integer:
            resolve_integer(spec, path, *n, at);
            break;
        case KeyType::Boolean:
            if (!n->is_boolean()) fail_at(at, path, "must be true or false");
            break;
        case KeyType::NumberList:
            resolve_list(spec, path, parent, leaf, *n, at);
            break;
        case KeyType::Point:
        case KeyType::Points:
        case KeyType::PointLists:
            resolve_points(spec.type, path, parent, leaf, *n, at);
            break;
        case KeyType::TextList:
            resolve_text_list(path, *n, at);
            break;
        case KeyType::Text:
            resolve_text(spec, path, *n, at);
            break;
    }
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

using Parents = std::vector<std::pair<toml::table*, std::vector<std::string>>>;

/// The tables that hold the key `segs` (a '*' segment expands over every named sub-table);
/// the sections other than gate, water and probes are created so that their defaults fill.
Parents parents_of(toml::table& root, const std::vector<std::string>& segs, const Origins& o) {
    Parents parents{{&root, {}}};
    for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
        Parents next;
        for (auto& [t, names] : parents) {
            if (segs[i] == "*") {
                for (auto& [k, node] : *t) {
                    auto ns = names;
                    ns.emplace_back(k.str());
                    if (!node.is_table())
                        fail(o, {join(ns)}, "must be a table, e.g. [" + join(ns) + "]");
                    next.emplace_back(node.as_table(), ns);
                }
                continue;
            }
            toml::node* n = t->get(segs[i]);
            auto ns = names;
            ns.push_back(segs[i]);
            if (!n) {
                const bool optional_section = segs[i] == "gate" || segs[i] == "water" ||
                                              segs[i] == "probes" || segs[i] == "solids";
                if (optional_section) continue;
                t->insert(segs[i], toml::table{});
                n = t->get(segs[i]);
            }
            if (!n->is_table()) fail(o, {join(ns)}, "must be a table, e.g. [" + join(ns) + "]");
            next.emplace_back(n->as_table(), ns);
        }
        parents = std::move(next);
    }
    return parents;
}

}  // namespace

/// Whether water.<name>.<leaf> (table `t`) is resolved for the body's shape: a box takes
/// x_min .. y_max, a polygon its points, a fill its seed and level; a key of another shape is
/// refused, one the shape needs required.
bool water_key_applies(const std::string& leaf, const toml::table& t, const std::string& body,
                       const Origins& o) {
    const std::string shape = t["shape"].value<std::string>().value_or("box");
    if (leaf == "shape") return true;
    const bool box_key = leaf == "x_min" || leaf == "x_max" || leaf == "y_min" || leaf == "y_max";
    const bool uses =
        box_key ? shape == "box" : (leaf == "points" ? shape == "polygon" : shape == "fill");
    const std::string path = body + "." + leaf;
    if (!uses) {
        if (t.contains(leaf))
            fail(o, {path, body + ".shape"},
                 "has no effect on a " + shape + " water body: remove it");
        return false;
    }
    if (!box_key && !t.contains(leaf))
        fail(o, {path, body + ".shape"}, "is required for a " + shape + " water body");
    return true;
}

void resolve(toml::table& root, const Origins& o) {
    for (const KeySpec& spec : case_schema()) {
        const auto segs = split_path(spec.path);
        const ProbeKeyUse* use =
            segs.size() == 3 && segs[0] == "probes" ? probe_key_use(segs[2]) : nullptr;
        const bool water = segs.size() == 3 && segs[0] == "water";
        for (auto& [t, names] : parents_of(root, segs, o)) {
            auto full = names;
            full.push_back(segs.back());
            if (use && !probe_key_applies(*use, *t, join(names), join(full), o)) continue;
            if (water && !water_key_applies(segs.back(), *t, join(names), o)) continue;
            resolve_key(spec, join(full), *t, segs.back(), o);
        }
    }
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
        // The values that resolver filled (as it was then: these are not the schema's rows).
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

}  // namespace wcmps::case_detail
