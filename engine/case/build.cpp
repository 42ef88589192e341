// SPDX-License-Identifier: MIT
// build(): the typed CaseConfig of a resolved case, one reader per section, with the checks
// that involve several keys; default_config() from the schema's defaults.
#include "engine/case/loader_internal.hpp"
#include "engine/scene/scene.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace wcmps::case_detail {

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

namespace {

int int32_at(const toml::table& t, std::string_view path) {
    return static_cast<int>(int_at(t, path));
}

// ---- Readers: one per section of the case file (no checks; resolve() did the schema's) ----

void read_scene(const toml::table& t, CaseConfig& c) {
    c.name = str_at(t, "case.name");
    c.description = str_at(t, "case.description");
    c.tank.length = real_at(t, "tank.length");
    c.tank.height = real_at(t, "tank.height");
    c.tank.right = named_at(t, "tank.right", kEndKinds);
    c.tank.truncate = bool_at(t, "tank.truncate");
    c.spacing = real_at(t, "particles.spacing");
    c.hydrostatic_init = bool_at(t, "particles.hydrostatic");
    c.rho0 = real_at(t, "physics.density");
    c.nu = real_at(t, "physics.viscosity");
    c.g = real_at(t, "physics.gravity");
    if (auto v = t.at_path("eos.sound_speed").value<double>()) c.sound_speed = *v;
    c.gamma = real_at(t, "eos.gamma");
}

void read_mps(const toml::table& t, MpsConfig& m) {
    m.re = real_at(t, "mps.re");
    m.beta = real_at(t, "mps.beta");
    m.gradient = named_at(t, "mps.gradient", kGradientForms);
    m.theta = real_at(t, "mps.theta");
    m.clip_negative = bool_at(t, "mps.clip_negative");
    m.collision = bool_at(t, "mps.collision");
    m.collision_distance = real_at(t, "mps.collision_distance");
    m.collision_restitution = real_at(t, "mps.collision_restitution");
}

void read_remedies(const toml::table& t, RemediesConfig& r) {
    r.pnd_continuity = named_at(t, "remedies.pnd", kPndModes);
    r.pnd_diffusion_gradient =
        named_at(t, "remedies.pnd_diffusion_correction", kPndDiffusionCorrections);
    r.pnd_walls = bool_at(t, "remedies.pnd_walls");
    r.wall_pressure_fluid = named_at(t, "remedies.wall_pressure", kWallPressures);
    r.pnd_diffusion = real_at(t, "remedies.pnd_diffusion");
    r.pnd_diffusion_walls = t.at_path("remedies.pnd_diffusion_walls")
                                .value<double>()
                                .value_or(r.pnd_diffusion);  // absent: the fluid's
    r.shifting = real_at(t, "remedies.shifting");
    r.corrected_gradient = bool_at(t, "remedies.corrected_gradient");
    r.corrected_gradient_det_min = real_at(t, "remedies.corrected_gradient_det_min");
    r.pressure_smoothing = real_at(t, "remedies.pressure_smoothing");
    r.artificial_viscosity = real_at(t, "remedies.artificial_viscosity");
    r.av_compressive_only = named_at(t, "remedies.artificial_viscosity_pairs", kViscosityPairs);
    r.dpc = real_at(t, "remedies.dpc");
    r.dpc_distance = real_at(t, "remedies.dpc_distance");
    r.bulk_viscosity = real_at(t, "remedies.bulk_viscosity");
}

void read_implicit(const toml::table& t, ImplicitMpsConfig& m, IisphConfig& i) {
    m.source = named_at(t, "implicit_mps.source", kPpeSources);
    m.laplacian = named_at(t, "implicit_mps.laplacian", kPpeLaplacians);
    m.re_density = real_at(t, "implicit_mps.re_density");
    m.re_laplacian = real_at(t, "implicit_mps.re_laplacian");
    m.tolerance = real_at(t, "implicit_mps.tolerance");
    m.max_iterations = int32_at(t, "implicit_mps.max_iterations");
    m.compressibility = real_at(t, "implicit_mps.compressibility");
    m.gamma_r = real_at(t, "implicit_mps.gamma_r");
    m.incomplete_cholesky = named_at(t, "implicit_mps.preconditioner", kPreconditioners);
    i.eta = real_at(t, "iisph.eta");
    i.omega = real_at(t, "iisph.omega");
    i.xsph = real_at(t, "iisph.xsph");
    i.absolute_error = named_at(t, "iisph.error_measure", kErrorMeasures);
    i.warm_start = real_at(t, "iisph.warm_start");
    i.min_iterations = int32_at(t, "iisph.min_iterations");
    i.max_iterations = int32_at(t, "iisph.max_iterations");
    i.retries = int32_at(t, "iisph.retries");
    i.h = real_at(t, "iisph.smoothing_length");
    i.lattice_volume = named_at(t, "iisph.boundary_volume", kBoundaryVolumes);
}

void read_run(const toml::table& t, CaseConfig& c) {
    c.walls.layers = int32_at(t, "walls.layers");
    c.method = named_at(t, "solver.method", kMethods);
    c.precision_choice = named_at(t, "solver.precision", kPrecisionChoices);
    c.sps.enabled = bool_at(t, "sps.enabled");
    c.sps.cs = real_at(t, "sps.cs");
    c.t_end = real_at(t, "time.end");
    c.courant = real_at(t, "time.courant");
    c.dt_max = real_at(t, "time.dt_max");
    c.snapshots = bool_at(t, "output.snapshots");
    c.checkpoint_steps = static_cast<long>(int_at(t, "output.checkpoint_steps"));
    c.checkpoint_wall_interval = real_at(t, "output.checkpoint_wall_interval");
    c.snapshot_interval = real_at(t, "output.snapshot_interval");
    c.probe_interval = real_at(t, "output.probe_interval");
    if (auto v = t.at_path("limits.max_memory").value<double>()) c.max_memory = *v;
    c.max_density_error = real_at(t, "limits.max_density_error");
    c.max_lost_particles = int32_at(t, "limits.max_lost_particles");
}

void read_analysis(const toml::table& t, CaseConfig& c) {
    c.reference_time_origin = real_at(t, "reference.time_origin");
    c.reference_lowpass_hz = real_at(t, "reference.lowpass_hz");
    for (const toml::node& e : *t.at_path("oscillation.cutoffs_hz").as_array())
        c.osc_cutoffs_hz.push_back(e.value<double>().value());
    for (const toml::node& e : *t.at_path("oscillation.window").as_array())
        c.osc_window.push_back(e.value<double>().value());
    c.osc_spatial = bool_at(t, "oscillation.spatial");
    c.osc_hydrostatic = bool_at(t, "oscillation.hydrostatic");
    if (auto v = t.at_path("reference.t_max").value<double>()) c.reference_t_max = *v;
}

// ---- Checks of several keys ----

void check_remedies(const toml::table& t, const Origins& o, const RemediesConfig& r) {
    if (r.pnd_walls && !r.pnd_continuity)
        fail(o, {"remedies.pnd_walls", "remedies.pnd"}, "needs remedies.pnd = \"continuity\"");
    if (r.wall_pressure_fluid && r.pnd_walls)
        fail(o, {"remedies.wall_pressure", "remedies.pnd_walls"},
             "\"fluid\" replaces the wall-layer pressure that remedies.pnd_walls = true gives; "
             "choose one");
    if (auto v = t.at_path("remedies.pnd_diffusion_walls").value<double>()) {
        if (!r.pnd_walls)
            fail(o, {"remedies.pnd_diffusion_walls", "remedies.pnd_walls"},
                 "needs remedies.pnd_walls = true");
        if (r.pnd_diffusion <= 0 && *v > 0)
            fail(o, {"remedies.pnd_diffusion_walls", "remedies.pnd_diffusion"},
                 "needs remedies.pnd_diffusion > 0 (the walls' diffusion sum is computed with the "
                 "fluid's)");
    }
}

void check_solvers(const Origins& o, const CaseConfig& c) {
    if (c.implicit_mps.re_laplacian < c.implicit_mps.re_density)
        fail(o, {"implicit_mps.re_laplacian", "implicit_mps.re_density"},
             "must be at least implicit_mps.re_density (the cell list is sized for the larger)");
    if (c.iisph.min_iterations > c.iisph.max_iterations)
        fail(o, {"iisph.min_iterations", "iisph.max_iterations"},
             "must not exceed iisph.max_iterations");
    if (c.method == Method::Wcmps) return;
    if (c.precision_choice == PrecisionChoice::Single)
        fail(o, {"solver.precision", "solver.method"},
             "single precision is implemented for solver.method = \"wcmps\" only");
    // The remedies of method.md §4 are cures of the weakly compressible scheme; the implicit
    // methods have no equation of state for them to act on.
    const RemediesConfig& r = c.remedies;
    const char* on = r.pnd_continuity             ? "remedies.pnd"
                     : r.shifting > 0             ? "remedies.shifting"
                     : r.corrected_gradient       ? "remedies.corrected_gradient"
                     : r.pressure_smoothing > 0   ? "remedies.pressure_smoothing"
                     : r.artificial_viscosity > 0 ? "remedies.artificial_viscosity"
                     : r.dpc > 0                  ? "remedies.dpc"
                     : r.bulk_viscosity > 0       ? "remedies.bulk_viscosity"
                     : r.wall_pressure_fluid      ? "remedies.wall_pressure"
                                                  : nullptr;
    if (on)
        fail(o, {on, "solver.method"},
             "applies to solver.method = \"wcmps\" only (set it to its default)");
}

/// The PND diffusion is explicit: n_i += dt delta l0 c0 (2d/(lambda n0)) sum (n_j - n_i) w_ij.
/// With dt <= C l0 / c0 (method.md §1.8) a mode e^{i k.r} of the PND changes in one step by the
/// factor 1 - W S(k), W = delta C 2d l0^2 / lambda, S(k) <= S_max the lattice's worst mode
/// (kernels::diffusion_worst_mode, 1.164 at re = 4 l0); the step is stable for W S_max <= 2
/// (a still tank at re = 4 l0 is stable at W S_max = 1.77 and blows up at 2.05). A disordered
/// flow is not the lattice, so the loader keeps a margin: it refuses W S_max > 1.6, where the
/// worst lattice mode would still change by -0.6 per step.
constexpr double kDiffusionModeLimit = 1.6;

void check_diffusion_stability(const Origins& o, const CaseConfig& c) {
    if (c.method != Method::Wcmps || !c.remedies.pnd_continuity) return;
    const kernels::CubicWeight w(c.mps.re * c.spacing);
    const auto lat = kernels::square_lattice_constants(w, c.spacing);
    const double worst = kernels::diffusion_worst_mode(w, c.spacing);
    const double per_delta = c.courant * 2 * kDim * c.spacing * c.spacing / lat.lambda * worst;
    for (const auto& [key, delta] :
         {std::pair<const char*, double>{"remedies.pnd_diffusion", c.remedies.pnd_diffusion},
          {"remedies.pnd_diffusion_walls",
           c.remedies.pnd_walls ? c.remedies.pnd_diffusion_walls : 0.0}})
        if (delta * per_delta > kDiffusionModeLimit)
            fail(o, {key, "time.courant"},
                 "= " + fmt_number(delta) +
                     " makes the explicit PND diffusion unstable at "
                     "time.courant = " +
                     fmt_number(c.courant) +
                     " (delta C 2d l0^2/lambda S_max = " + fmt_number(delta * per_delta) + " > " +
                     fmt_number(kDiffusionModeLimit) + ", S_max = " + fmt_number(worst) +
                     " the lattice's worst mode): lower it below " +
                     fmt_number(kDiffusionModeLimit / per_delta) + " or lower time.courant");
}

/// Single precision stores positions in float relative to the centre of the particles' box:
/// a coordinate rounds by up to 2^-25 of the extent (the modelled tank with its wall layers:
/// tank.truncate may cut a long channel far shorter than tank.length). The passes were validated at
/// 1e-5 l0 (the Zhou tank, 3.22 m at l0 = 0.01 m: ten-run ensemble) and 2.7e-5 l0 (LaRocque);
/// beyond 1e-4 l0 (an extent of 3,355 l0) the rounding of r_j - r_i would reach 1e-4 of a pair's
/// distance and the number density's error grows with it (method.md §1.9): refused there.
constexpr double kSingleRoundingMax = 1e-4;  // of l0
/// The extent [l0] at which the rounding reaches kSingleRoundingMax: 3,355.
constexpr long kSingleExtentMax = static_cast<long>(kSingleRoundingMax * (1L << 25));

/// solver.precision resolved: single, asked for or by auto, where the passes have a float form
/// (WC-MPS) and the tank's rounding stays within kSingleRoundingMax; an explicit single beyond it
/// is refused, auto falls back to double and says why.
void resolve_precision(const Origins& o, CaseConfig& c) {
    using kernels::Precision;
    if (c.precision_choice == PrecisionChoice::Double) {
        c.precision = Precision::Double;
        c.precision_reason = "solver.precision = \"double\"";
        return;
    }
    const bool asked = c.precision_choice == PrecisionChoice::Single;
    const std::string by = asked ? "solver.precision = \"single\"" : "solver.precision = \"auto\"";
    if (c.method != Method::Wcmps) {  // an explicit single was refused by check_solvers
        c.precision = Precision::Double;
        c.precision_reason = by + ": double, the only precision of solver.method = \"" +
                             std::string(name_of(kMethods, c.method)) + "\"";
        return;
    }
    const SceneInfo sc = scene_extent(c, c.mps.re * c.spacing);
    const double walls = 2.0 * sc.wall_layers * c.spacing;
    const double extent = std::max(sc.length, c.tank.height) + walls;
    const double rounding = c.spacing > 0 ? std::ldexp(extent, -25) / c.spacing : 0.0;
    if (rounding > kSingleRoundingMax) {
        std::ostringstream m;
        m << "single precision rounds a coordinate by " << rounding
          << " of l0 in this tank (extent " << extent << " m / l0 " << c.spacing << " m); at most "
          << kSingleRoundingMax << " (an extent of " << kSingleExtentMax << " l0) is allowed";
        if (asked)
            fail(o, {"solver.precision", "particles.spacing"},
                 m.str() + ": use solver.precision = \"double\"");
        c.precision = Precision::Double;
        c.precision_reason = by + ": double, as " + m.str();
        return;
    }
    c.precision = Precision::Single;
    std::ostringstream m;
    m << by << ": single, WC-MPS in a modelled tank of " << std::lround(extent / c.spacing)
      << " l0 (at most " << kSingleExtentMax << ")";
    c.precision_reason = m.str();
}

void check_analysis(const Origins& o, const CaseConfig& c) {
    if (!c.osc_window.empty() && (c.osc_window.size() != 2 || !(c.osc_window[1] > c.osc_window[0])))
        fail(o, {"oscillation.window"}, "must be empty or [t0, t1] with t1 > t0");
    for (const double fc : c.osc_cutoffs_hz)
        if (!(fc > 0) || !(fc < 0.45 / c.probe_interval))
            fail(o, {"oscillation.cutoffs_hz", "output.probe_interval"},
                 "entries must lie in (0, 0.45 / output.probe_interval) Hz (sampling of the "
                 "probes)");
}

}  // namespace

CaseConfig build(const toml::table& t, const Origins& o) {
    CaseConfig c;
    read_scene(t, c);
    if (c.name.empty() || c.name.find_first_of("/\\ ") != std::string::npos)
        fail(o, {"case.name"}, "must be a non-empty name without '/', '\\' or spaces");
    read_mps(t, c.mps);
    read_remedies(t, c.remedies);
    check_remedies(t, o, c.remedies);
    read_run(t, c);
    read_implicit(t, c.implicit_mps, c.iisph);
    check_solvers(o, c);
    check_diffusion_stability(o, c);
    read_analysis(t, c);
    check_analysis(o, c);
    build_geometry(t, o, c);
    resolve_precision(o, c);  // after the geometry: the modelled channel sets the extent
    build_probes(t, o, c);
    return c;
}

}  // namespace wcmps::case_detail

namespace wcmps {

CaseConfig default_config() {
    using namespace case_detail;
    // The default preset's keys first (remedies.preset unset: its default), then every other key
    // with a default at it; a required key at zero or empty; no water, gate, probes. So the
    // configuration equals that of a minimal case file.
    toml::table t;
    Origins origins;
    apply_preset(t, origins);
    for (const KeySpec& k : case_schema()) {
        const auto segs = split_path(k.path);
        if (k.def == "-" || segs[0] == "gate" || segs[0] == "water" || segs[0] == "probes" ||
            segs[0] == "solids")
            continue;
        if (!t.contains(segs[0])) t.insert(segs[0], toml::table{});
        toml::table& sect = *t[segs[0]].as_table();
        if (sect.contains(segs[1])) continue;  // filled by the preset
        if (!k.def.empty())
            sect.insert(segs[1], *toml::parse("v = " + std::string(k.def)).get("v"));
        else if (k.type == KeyType::Text)
            sect.insert(segs[1], std::string());
        else
            sect.insert(segs[1], 0.0);
    }
    CaseConfig c;
    read_scene(t, c);
    read_mps(t, c.mps);
    read_remedies(t, c.remedies);
    read_run(t, c);
    read_implicit(t, c.implicit_mps, c.iisph);
    read_analysis(t, c);
    return c;
}

}  // namespace wcmps
