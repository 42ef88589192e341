// SPDX-License-Identifier: MIT
#include "engine/case_loader.hpp"

#include "engine/case_schema.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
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

[[noreturn]] void fail(std::string_view source, std::string_view key, const std::string& what) {
    throw CaseError(std::string(source) + ": key '" + std::string(key) + "': " + what);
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

void apply_override(toml::table& root, const std::string& spec) {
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
}

/// remedies.preset (issue 4): fill the keys of a tested combination of remedies where the case
/// and the --set overrides leave them unset, before the defaults are filled, so that a key that
/// is set wins and the resolved case (the run's case.toml) lists every value the run used. The
/// remedies cure the weakly compressible scheme only: for the implicit solvers the preset
/// fills nothing (the Zhou case, which sets it, also runs them). Values that are not strings
/// are left for resolve() to report.
void apply_preset(toml::table& root) {
    const auto preset = root.at_path("remedies.preset").value<std::string>();
    if (!preset || *preset != "quiet") return;
    if (root.at_path("solver.method").value<std::string>().value_or("wcmps") != "wcmps") return;
    toml::table* r = root["remedies"].as_table();  // exists: it holds the preset
    const auto fill = [](toml::table& t, const char* key, auto value) {
        if (!t.contains(key)) t.insert(key, value);
    };
    // The ensembles behind these values: README, "The quiet preset". The continuity PND and
    // its walls (delta-MPS, method.md §4.2) carry the pressure; shifting (§4.3) keeps the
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
                 const std::string& leaf, std::string_view source) {
    toml::node* n = parent.get(leaf);
    if (!n) {
        if (spec.def.empty()) fail(source, path, "is required but missing");
        if (spec.def == "-") return false;
        toml::table d = toml::parse("v = " + std::string(spec.def));
        parent.insert(leaf, *d.get("v"));
        return true;
    }
    const std::string at = where(*n, source);
    switch (spec.type) {
        case KeyType::Number: {
            double v = 0;
            if (auto* i = n->as_integer()) {
                v = static_cast<double>(i->get());
                parent.insert_or_assign(leaf, v);  // store as float from here on
            } else if (auto* f = n->as_floating_point()) {
                v = f->get();
            } else {
                fail(at, path, "must be a number (unit: " + std::string(spec.unit) + ")");
            }
            if (!std::isfinite(v)) fail(at, path, "must be finite");
            std::ostringstream got;
            got << v;
            if (spec.min_open ? !(v > spec.min) : !(v >= spec.min)) {
                std::ostringstream lim;
                lim << spec.min;
                fail(at, path,
                     std::string("must be ") + (spec.min_open ? "> " : ">= ") + lim.str() +
                         " (got " + got.str() + ")");
            }
            if (!(v <= spec.max)) {
                std::ostringstream lim;
                lim << spec.max;
                fail(at, path, "must be <= " + lim.str() + " (got " + got.str() + ")");
            }
            break;
        }
        case KeyType::Integer: {
            auto* i = n->as_integer();
            if (!i) fail(at, path, "must be an integer");
            const auto v = static_cast<double>(i->get());
            if (v < spec.min || v > spec.max) {
                std::ostringstream os;
                os << "must be in [" << spec.min << ", " << spec.max << "] (got " << i->get()
                   << ")";
                fail(at, path, os.str());
            }
            break;
        }
        case KeyType::Boolean:
            if (!n->is_boolean()) fail(at, path, "must be true or false");
            break;
        case KeyType::NumberList: {
            toml::array* arr = n->as_array();
            if (!arr) fail(at, path, "must be a list of numbers, e.g. [0.5, 1.0]");
            if (arr->size() > 1000) fail(at, path, "has more than 1000 entries");
            toml::array values;
            for (const toml::node& e : *arr) {
                double v = 0;
                if (auto* i = e.as_integer())
                    v = static_cast<double>(i->get());
                else if (auto* f = e.as_floating_point())
                    v = f->get();
                else
                    fail(at, path, "must be a list of numbers, e.g. [0.5, 1.0]");
                if (!std::isfinite(v) || v < spec.min || v > spec.max) {
                    std::ostringstream os;
                    os << "entries must be finite and >= " << spec.min << " (got " << v << ")";
                    fail(at, path, os.str());
                }
                values.push_back(v);
            }
            parent.insert_or_assign(leaf, std::move(values));
            break;
        }
        case KeyType::Text: {
            auto* s = n->as_string();
            if (!s) fail(at, path, "must be a string");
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
                    fail(at, path, "'" + s->get() + "' is not one of: " + allowed);
                }
            }
            break;
        }
    }
    return true;
}

void resolve(toml::table& root, std::string_view source) {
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
                            fail(where(node, source), join(ns),
                                 "must be a table, e.g. [" + join(ns) + "]");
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
                        fail(where(*n, source), join(ns),
                             "must be a table, e.g. [" + join(ns) + "]");
                    next.emplace_back(n->as_table(), ns);
                }
            }
            parents = std::move(next);
        }
        for (auto& [t, names] : parents) {
            auto full = names;
            full.push_back(segs.back());
            resolve_key(spec, join(full), *t, segs.back(), source);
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

CaseConfig build(const toml::table& t, std::string_view source) {
    CaseConfig c;
    c.name = str_at(t, "case.name");
    if (c.name.empty() || c.name.find_first_of("/\\ ") != std::string::npos)
        fail(source, "case.name", "must be a non-empty name without '/', '\\' or spaces");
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
    c.re_over_l0 = real_at(t, "mps.re");
    c.beta = real_at(t, "mps.beta");
    const std::string grad = str_at(t, "mps.gradient");
    using GF = kernels::GradientForm;
    c.gradient = grad == "plain"       ? GF::Plain
                 : grad == "min"       ? GF::MinI
                 : grad == "symmetric" ? GF::Symmetric
                 : grad == "pnd"       ? GF::PndWeighted
                 : grad == "cmps_i"    ? GF::CmpsI
                                       : GF::Cmps;
    c.theta = real_at(t, "mps.theta");
    c.clip_negative = bool_at(t, "mps.clip_negative");
    c.collision = bool_at(t, "mps.collision");
    c.collision_distance = real_at(t, "mps.collision_distance");
    c.collision_restitution = real_at(t, "mps.collision_restitution");
    c.wall_layers = static_cast<int>(int_at(t, "walls.layers"));
    const std::string dp = str_at(t, "walls.dummy_pressure");
    c.dummy_pressure = dp == "eos"    ? DummyPressure::Eos
                       : dp == "none" ? DummyPressure::None
                                      : DummyPressure::Wall;
    c.pnd_continuity = str_at(t, "remedies.pnd") == "continuity";
    c.pnd_kernel_rate = str_at(t, "remedies.pnd_rate") == "kernel";
    c.pnd_diffusion_gradient = str_at(t, "remedies.pnd_diffusion_correction") == "gradient";
    c.pnd_walls = bool_at(t, "remedies.pnd_walls");
    if (c.pnd_walls && (!c.pnd_continuity || !c.pnd_kernel_rate))
        fail(source, "remedies.pnd_walls",
             "needs remedies.pnd = \"continuity\" and remedies.pnd_rate = \"kernel\"");
    c.wall_pressure_fluid = str_at(t, "remedies.wall_pressure") == "fluid";
    if (c.wall_pressure_fluid && c.pnd_walls)
        fail(source, "remedies.wall_pressure",
             "\"fluid\" replaces the wall-layer pressure that remedies.pnd_walls = true gives; "
             "choose one");
    c.pnd_diffusion = real_at(t, "remedies.pnd_diffusion");
    c.pnd_diffusion_walls = c.pnd_diffusion;
    if (auto v = t.at_path("remedies.pnd_diffusion_walls").value<double>()) {
        if (!c.pnd_walls)
            fail(source, "remedies.pnd_diffusion_walls", "needs remedies.pnd_walls = true");
        if (c.pnd_diffusion <= 0 && *v > 0)
            fail(source, "remedies.pnd_diffusion_walls",
                 "needs remedies.pnd_diffusion > 0 (the walls' diffusion sum is computed with the "
                 "fluid's)");
        c.pnd_diffusion_walls = *v;
    }
    c.shifting = real_at(t, "remedies.shifting");
    c.corrected_gradient = bool_at(t, "remedies.corrected_gradient");
    c.corrected_gradient_det_min = real_at(t, "remedies.corrected_gradient_det_min");
    c.pressure_smoothing = real_at(t, "remedies.pressure_smoothing");
    c.artificial_viscosity = real_at(t, "remedies.artificial_viscosity");
    c.av_compressive_only = str_at(t, "remedies.artificial_viscosity_pairs") == "approaching";
    c.dpc = real_at(t, "remedies.dpc");
    c.dpc_distance = real_at(t, "remedies.dpc_distance");
    c.bulk_viscosity = real_at(t, "remedies.bulk_viscosity");
    const std::string method = str_at(t, "solver.method");
    c.method = method == "mps" ? Method::Mps : method == "iisph" ? Method::Iisph : Method::Wcmps;
    const std::string src = str_at(t, "implicit_mps.source");
    c.ppe_source = src == "mixed"    ? PpeSource::Mixed
                   : src == "hs"     ? PpeSource::Hs
                   : src == "hs_ecs" ? PpeSource::HsEcs
                                     : PpeSource::Pnd;
    c.ppe_laplacian =
        str_at(t, "implicit_mps.laplacian") == "hl" ? PpeLaplacian::Hl : PpeLaplacian::Standard;
    c.mps_cubic_weight = str_at(t, "implicit_mps.weight") == "cubic";
    c.mps_re_density = real_at(t, "implicit_mps.re_density");
    c.mps_re_laplacian = real_at(t, "implicit_mps.re_laplacian");
    if (c.mps_re_laplacian < c.mps_re_density)
        fail(source, "implicit_mps.re_laplacian",
             "must be at least implicit_mps.re_density (the cell list is sized for the larger)");
    c.ppe_tolerance = real_at(t, "implicit_mps.tolerance");
    c.ppe_max_iterations = static_cast<int>(int_at(t, "implicit_mps.max_iterations"));
    c.ppe_compressibility = real_at(t, "implicit_mps.compressibility");
    c.ppe_gamma_r = real_at(t, "implicit_mps.gamma_r");
    c.ppe_incomplete_cholesky = str_at(t, "implicit_mps.preconditioner") == "ic";
    c.iisph_eta = real_at(t, "iisph.eta");
    c.iisph_omega = real_at(t, "iisph.omega");
    c.iisph_xsph = real_at(t, "iisph.xsph");
    c.iisph_absolute_error = str_at(t, "iisph.error_measure") == "absolute";
    c.iisph_warm_start = real_at(t, "iisph.warm_start");
    c.iisph_min_iterations = static_cast<int>(int_at(t, "iisph.min_iterations"));
    c.iisph_max_iterations = static_cast<int>(int_at(t, "iisph.max_iterations"));
    c.iisph_retries = static_cast<int>(int_at(t, "iisph.retries"));
    if (c.iisph_min_iterations > c.iisph_max_iterations)
        fail(source, "iisph.min_iterations", "must not exceed iisph.max_iterations");
    c.iisph_h = real_at(t, "iisph.smoothing_length");
    c.iisph_lattice_volume = str_at(t, "iisph.boundary_volume") == "lattice";
    if (c.method != Method::Wcmps) {
        // The remedies of method.md §4 are cures of the weakly compressible scheme; the implicit
        // methods have no equation of state for them to act on.
        const char* on = c.pnd_continuity             ? "remedies.pnd"
                         : c.shifting > 0             ? "remedies.shifting"
                         : c.corrected_gradient       ? "remedies.corrected_gradient"
                         : c.pressure_smoothing > 0   ? "remedies.pressure_smoothing"
                         : c.artificial_viscosity > 0 ? "remedies.artificial_viscosity"
                         : c.dpc > 0                  ? "remedies.dpc"
                         : c.bulk_viscosity > 0       ? "remedies.bulk_viscosity"
                         : c.wall_pressure_fluid      ? "remedies.wall_pressure"
                                                      : nullptr;
        if (on)
            fail(source, on, "applies to solver.method = \"wcmps\" only (set it to its default)");
    }
    c.sps = bool_at(t, "sps.enabled");
    c.cs = real_at(t, "sps.cs");
    c.sps_nut_gradient_all = str_at(t, "sps.nut_gradient") == "all";
    c.t_end = real_at(t, "time.end");
    c.courant = real_at(t, "time.courant");
    c.dt_max = real_at(t, "time.dt_max");
    if (c.method == Method::Wcmps && c.pnd_continuity) {
        // The PND diffusion is explicit: n_i += dt delta l0 c0 (2d/(lambda n0)) sum (n_j - n_i)
        // w_ij. With dt <= C l0 / c0 (method.md §1.8) the weight of n_i in one step is at most
        // delta C 2d l0^2 / lambda (a full support); its highest lattice mode is amplified
        // beyond 1 somewhat above 1 (still tank, re = 4 l0: stable at 1.52, blown up at 1.76).
        // So a delta that would reach 1 at this Courant number is refused.
        const kernels::CubicWeight w(c.re_over_l0 * c.spacing);
        const auto lat = kernels::square_lattice_constants(w, c.spacing);
        const double per_delta = c.courant * 2 * kDim * c.spacing * c.spacing / lat.lambda;
        for (const auto& [key, delta] :
             {std::pair<const char*, double>{"remedies.pnd_diffusion", c.pnd_diffusion},
              {"remedies.pnd_diffusion_walls", c.pnd_walls ? c.pnd_diffusion_walls : 0.0}})
            if (delta * per_delta > 1)
                fail(source, key,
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
    c.max_density_error = real_at(t, "limits.max_density_error");
    c.max_lost_particles = static_cast<int>(int_at(t, "limits.max_lost_particles"));
    c.reference_time_origin = real_at(t, "reference.time_origin");
    c.reference_lowpass_hz = real_at(t, "reference.lowpass_hz");
    for (const toml::node& e : *t.at_path("oscillation.cutoffs_hz").as_array())
        c.osc_cutoffs_hz.push_back(e.value<double>().value());
    for (const toml::node& e : *t.at_path("oscillation.window").as_array())
        c.osc_window.push_back(e.value<double>().value());
    if (!c.osc_window.empty() && (c.osc_window.size() != 2 || !(c.osc_window[1] > c.osc_window[0])))
        fail(source, "oscillation.window", "must be empty or [t0, t1] with t1 > t0");
    for (const double fc : c.osc_cutoffs_hz)
        if (!(fc > 0) || !(fc < 0.45 / c.probe_interval))
            fail(source, "oscillation.cutoffs_hz",
                 "entries must lie in (0, 0.45 / output.probe_interval) Hz (sampling of the "
                 "probes)");
    c.osc_spatial = bool_at(t, "oscillation.spatial");
    c.osc_hydrostatic = bool_at(t, "oscillation.hydrostatic");
    if (auto v = t.at_path("reference.t_max").value<double>()) c.reference_t_max = *v;

    const Real l0 = c.spacing;
    const Real L = c.tank.length, H = c.tank.height;
    auto ratio_check = [&](Real extent, std::string_view key) {
        if (extent / l0 > 2.0e5)
            fail(source, key,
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
            if (!(blk.x_max > blk.x_min)) fail(source, key + ".x_max", "must exceed x_min");
            if (!(blk.y_max > blk.y_min)) fail(source, key + ".y_max", "must exceed y_min");
            if (blk.x_max > L + 1e-12)
                fail(source, key + ".x_max",
                     "lies outside the tank (tank.length = " + std::to_string(L) + " m)");
            if (blk.y_max > H + 1e-12)
                fail(source, key + ".y_max",
                     "lies above the tank walls (tank.height = " + std::to_string(H) + " m)");
            if (blk.x_max - blk.x_min < l0 || blk.y_max - blk.y_min < l0)
                fail(source, key, "is thinner than one particle spacing");
            c.water.push_back(blk);
        }
    }
    if (c.water.empty()) fail(source, "water", "at least one [water.<name>] block is required");

    if (const toml::table* g = t["gate"].as_table()) {
        c.gate.enabled = true;
        for (const char* req : {"x", "height", "lift_speed"})
            if (!g->get(req))
                fail(source, std::string("gate.") + req, "is required when [gate] is given");
        c.gate.x = real_at(*g, "x");
        c.gate.height = real_at(*g, "height");
        c.gate.lift_speed = real_at(*g, "lift_speed");
        c.gate.lift_start = real_at(*g, "lift_start");
        c.gate.instant = bool_at(*g, "instant");
        if (c.gate.x >= L) fail(source, "gate.x", "lies outside the tank");
        if (c.gate.height > H + 1e-12) fail(source, "gate.height", "exceeds tank.height");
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
            if (pc.is_profile() && pc.times.empty())
                fail(source, key + ".times", "is required for a profile, e.g. times = [0.5, 1.0]");
            if (!pc.is_profile() && !pc.times.empty())
                fail(source, key + ".times", "applies to profiles only");
            for (const double tk : pc.times)
                if (tk > c.t_end) fail(source, key + ".times", "lies beyond time.end");
            if (pc.kind == ProbeKind::Bore && !b.get("threshold"))
                fail(source, key + ".threshold", "is required for a bore probe");
            if (pc.kind == ProbeKind::VelocityProfile) {
                if (!b.get("x")) fail(source, key + ".x", "is required for a velocity_profile");
                pc.x = real_at(b, "x");
                if (pc.x < 0 || pc.x > L) fail(source, key + ".x", "lies outside the tank");
            }
            if (str_at(b, "reference") == "shallow_water" &&
                !(pc.kind == ProbeKind::Front || pc.kind == ProbeKind::Bore || pc.is_profile()))
                fail(source, key + ".reference",
                     "\"shallow_water\" applies to front, bore and profile probes");
            pc.width = real_at(b, "width");
            pc.wall = str_at(b, "wall") == "left" ? WallSide::Left : WallSide::Right;
            pc.method =
                str_at(b, "method") == "surface" ? DepthMethod::Surface : DepthMethod::Volume;
            pc.source =
                str_at(b, "source") == "fluid" ? PressureSource::Fluid : PressureSource::Wall;
            pc.reference = str_at(b, "reference");
            pc.peer_file = str_at(b, "peer_file");
            pc.reference_t_scale = real_at(b, "reference_t_scale");
            pc.reference_value_scale = real_at(b, "reference_value_scale");
            if (pc.kind == ProbeKind::Depth) {
                if (!b.get("x")) fail(source, key + ".x", "is required for a depth probe");
                pc.x = real_at(b, "x");
                if (pc.x < 0 || pc.x > L) fail(source, key + ".x", "lies outside the tank");
            }
            if (pc.kind == ProbeKind::WallPressure) {
                if (!b.get("y")) fail(source, key + ".y", "is required for a wall_pressure probe");
                if (!b.get("diameter"))
                    fail(source, key + ".diameter", "is required for a wall_pressure probe");
                pc.y = real_at(b, "y");
                pc.diameter = real_at(b, "diameter");
                if (pc.y < 0 || pc.y > H) fail(source, key + ".y", "lies outside the wall");
                // A face shorter than l0 may hold no wall-layer particle centre (then it read
                // 0 Pa); one of length >= l0 always holds one.
                if (pc.source == PressureSource::Wall && pc.diameter < c.spacing)
                    fail(source, key + ".diameter",
                         "must be at least particles.spacing with source = \"wall\" (a shorter "
                         "face may hold no wall particle); source = \"fluid\" measures any "
                         "diameter");
                if (pc.wall == WallSide::Right && c.tank.right == EndKind::Outflow)
                    fail(source, key + ".wall", "the right end is an outflow, not a wall");
            }
            c.probes.push_back(pc);
        }
    }
    return c;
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
    for (const std::string& s : overrides)
        apply_override(root, s);
    apply_preset(root);
    resolve(root, source);
    CaseConfig c = build(root, source);
    c.source_path = std::string(source);
    c.case_dir = std::move(case_dir);
    std::ostringstream os;
    os << root;
    c.toml_text = os.str();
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
    std::ostringstream os;
    os << root;
    return os.str();
}

CaseConfig load_case_file(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CaseError(path + ": cannot open the case file");
    std::ostringstream os;
    os << in.rdbuf();
    const std::string text = os.str();
    if (text.size() > (1u << 22)) throw CaseError(path + ": case file larger than 4 MiB");
    const std::filesystem::path p(path);
    return load_case_text(text, path, p.parent_path().string(), overrides);
}

}  // namespace wcmps
