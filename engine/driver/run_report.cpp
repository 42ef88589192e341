// SPDX-License-Identifier: MIT
#include "engine/driver/run_report.hpp"

#include "engine/analysis/oscillation.hpp"
#include "engine/analysis/shallow_water.hpp"
#include "engine/analysis/validation.hpp"
#include "engine/driver/output_folder.hpp"

#include <omp.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace wcmps {

namespace {

nlohmann::json toml_to_json(const std::string& toml_text) {
    const toml::table t = toml::parse(toml_text);
    std::ostringstream os;
    os << toml::json_formatter{t};
    return nlohmann::json::parse(os.str());
}

/// The bodies of the scene, in id order (the particles' Body field).
nlohmann::json bodies_json(const SceneInfo& s) {
    nlohmann::json out = nlohmann::json::array();
    for (const BodyInfo& b : s.bodies)
        out.push_back({{"name", b.name},
                       {"id", b.id},
                       {"moving", b.moving},
                       {"moment_about_m", {b.about[0], b.about[1]}}});
    return out;
}

/// summary.json "derived": the quantities the engine derives from the case.
nlohmann::json derived_json(const CaseConfig& cfg, const Derived& d) {
    return {
        {"l0_m", d.l0},
        {"re_m", d.re},
        {"re_over_l0", cfg.mps.re},
        {"n0", d.n0},
        {"lambda_m2", d.lambda},
        {"lambda_over_l0_sq", d.lambda / (d.l0 * d.l0)},
        {"lattice_neighbours", d.lattice_neighbours},
        {"wall_layers", d.scene.wall_layers},
        {"dummy_layers", d.scene.wall_layers - 1},
        {"c0_m_per_s", d.c0},
        {"c0_derived", d.c0_derived},
        {"tait_B_Pa", d.stiffness},
        {"dt_acoustic_s", d.dt_acoustic},
        {"dt_body_s", d.dt_body},
        {"cell_size_m", d.cell_size},
        {"water_height_m", d.scene.water_height},
        {"tank_length_modelled_m", d.scene.length},
        {"tank_truncated", d.scene.truncated},
        {"truncation_note", d.scene.truncation_note},
        {"bodies", bodies_json(d.scene)},
        {"scene_notes", d.scene.notes},
    };
}

/// summary.json "particles": the counts of the scene and the fluid left at the end.
nlohmann::json particles_json(const Simulation& sim, const Derived& d) {
    return {{"fluid", d.scene.n_fluid},
            {"wall", d.scene.n_wall},
            {"dummy", d.scene.n_dummy},
            {"gate", d.scene.n_gate},
            {"total", d.scene.n_fluid + d.scene.n_wall + d.scene.n_dummy},
            {"fluid_at_end", sim.count(Kind::Fluid)}};
}

/// summary.json "run": steps, times, speed, the counters and the particles lost.
nlohmann::json run_json(const Simulation& sim, const CaseConfig& cfg, double wall,
                        long long particle_steps, int snapshots) {
    using nlohmann::json;
    const Derived& d = sim.derived();
    const double mass0 = d.scene.n_fluid * cfg.rho0 * d.l0 * d.l0;
    const double mass1 = sim.count(Kind::Fluid) * cfg.rho0 * d.l0 * d.l0;
    json lost = json::array();
    for (const LostParticle& p : sim.lost())
        lost.push_back(
            {{"id", p.id}, {"t_s", p.t}, {"x_m", p.x}, {"y_m", p.y}, {"reason", p.reason}});
    return {{"steps", sim.steps()},
            {"simulated_time_s", sim.time()},
            {"end_time_s", cfg.t_end},
            {"wall_time_s", wall},
            {"threads", omp_get_max_threads()},
            {"particle_steps", particle_steps},
            {"particle_steps_per_s", wall > 0 ? static_cast<double>(particle_steps) / wall : 0.0},
            {"dt_min_s", sim.dt_min()},
            {"dt_max_s", sim.dt_max_seen()},
            {"resorts", sim.resorts()},
            {"collision_pairs", sim.collisions()},
            {"peak_density_error", sim.peak_density_error()},
            {"final_density_error", sim.density_error()},
            {"fluid_mass_initial_kg_per_m", mass0},
            {"fluid_mass_final_kg_per_m", mass1},
            {"particles_lost", sim.lost().size()},
            {"lost", lost},
            {"outflow_particles", sim.outflow_count()},
            {"snapshots", snapshots}};
}

/// summary.json "phase_times_s": wall time of each phase of the step.
nlohmann::json phase_times_json(const PhaseTimes& pt) {
    return {{"sort_and_cell_list", pt.sort},
            {"viscous", pt.viscous},
            {"sps", pt.sps},
            {"predictor", pt.predictor},
            {"number_density", pt.density},
            {"eos", pt.eos},
            {"p_min", pt.pmin},
            {"pressure_gradient", pt.gradient},
            {"corrector", pt.corrector},
            {"collision", pt.collision},
            {"checks", pt.checks},
            {"ppe_assembly", pt.ppe_assembly},
            {"ppe_preconditioner", pt.ppe_setup},
            {"ppe_iterations", pt.ppe_solve},
            {"iisph_setup", pt.iisph_setup},
            {"iisph_iterations", pt.iisph_solve}};
}

/// summary.json "solver": the pressure solver's iterations and residuals.
nlohmann::json solver_json(const CaseConfig& cfg, const SolverStats& ss) {
    return {
        {"method", std::string(name_of(kMethods, cfg.method))},
        {"precision", precision_name(cfg.precision)},
        {"precision_reason", cfg.precision_reason},
        {"solves", ss.solves},
        {"iterations", ss.iterations},
        {"mean_iterations",
         ss.solves > 0 ? static_cast<double>(ss.iterations) / static_cast<double>(ss.solves) : 0.0},
        {"max_iterations", ss.max_iterations},
        {"last_residual", ss.last_residual},
        {"max_residual", ss.max_residual},
        {"residual_is", cfg.method == Method::Iisph ? "average density error / rho0"
                                                    : "relative residual ||b - A p|| / ||b||"},
        {"steps_not_converged", ss.not_converged},
        {"steps_retried_with_half_dt", ss.retries},
        {"solves_with_fallback", ss.fallbacks},
        {"unknowns_last", ss.rows}};
}

/// summary.json "probes": each series probe, its column in probes.csv and its reference.
nlohmann::json probes_json(const CaseConfig& cfg, const Derived& d) {
    nlohmann::json probes = nlohmann::json::array();
    const ProbeSet ps(cfg, d.scene);
    const auto cols = ps.columns();
    for (std::size_t k = 0; k < ps.series().size(); ++k) {
        const ProbeConfig& p = ps.series()[k];
        nlohmann::json entry{{"name", p.name},
                             {"column", cols[k + 1]},
                             {"reference", p.reference},
                             {"peer_file", p.peer_file},
                             {"reference_t_scale", p.reference_t_scale},
                             {"reference_value_scale", p.reference_value_scale}};
        if (p.kind == ProbeKind::WallPressure) {
            // Where it reads, and the normal it uses (from the water into the wall).
            const bool left = p.wall == WallSide::Left;
            entry["point_m"] = p.solid.empty() ? nlohmann::json{left ? 0.0 : d.scene.length, p.y}
                                               : nlohmann::json{p.face_point[0], p.face_point[1]};
            entry["normal"] = p.solid.empty() ? nlohmann::json{left ? -1.0 : 1.0, 0.0}
                                              : nlohmann::json{p.face_normal[0], p.face_normal[1]};
            entry["on"] =
                p.solid.empty() ? std::string(left ? "left wall" : "right wall") : p.solid;
        }
        probes.push_back(entry);
    }
    return probes;
}

/// summary.json "failure": what stopped the run, and the last good snapshot.
nlohmann::json failure_json(const Failure& failure, const Simulation& sim) {
    return {{"kind", failure.kind},
            {"message", failure.message},
            {"t_s", failure.t},
            {"step", failure.step},
            {"particle_id", failure.id},
            {"x_m", failure.x},
            {"y_m", failure.y},
            {"last_good_snapshot", "snapshots/last_good.h5"},
            {"last_good_time_s", sim.last_good_time()}};
}

}  // namespace

nlohmann::json summary_json(const Simulation& sim, const CaseConfig& cfg, double wall,
                            long long particle_steps, const std::string& status,
                            const Failure* failure, int snapshots) {
    using nlohmann::json;
    const Derived& d = sim.derived();
    json j;
    j["engine"] = {{"name", "wcmps"}, {"version", "0.1.0"}, {"method", method_name(cfg.method)}};
    j["status"] = status;
    j["case"] = {{"name", cfg.name},
                 {"description", cfg.description},
                 {"source", cfg.source_path},
                 {"case_dir", cfg.case_dir}};
    j["parameters"] = toml_to_json(cfg.toml_text);
    j["derived"] = derived_json(cfg, d);
    j["particles"] = particles_json(sim, d);
    j["run"] = run_json(sim, cfg, wall, particle_steps, snapshots);
    j["phase_times_s"] = phase_times_json(sim.phase_times());
    j["solver"] = solver_json(cfg, sim.solver_stats());
    j["probes"] = probes_json(cfg, d);
    j["reference_time_origin_s"] = cfg.reference_time_origin;
    if (failure) j["failure"] = failure_json(*failure, sim);
    j["outputs"] = {{"probes", "probes.csv"}, {"xdmf", "particles.xdmf"}, {"case", "case.toml"}};
    return j;
}

/// profiles/<name>.csv: t_s, coordinate, value (long format: one row per bin and time).
void write_profiles(const fs::path& dir, const ProbeSet& probes, const ProfileSeries& profiles) {
    if (probes.profiles().empty()) return;
    fs::create_directories(dir / "profiles");
    for (std::size_t k = 0; k < probes.profiles().size(); ++k) {
        const ProbeConfig& p = probes.profiles()[k];
        const auto [cname, vname] = probes.profile_columns(p);
        std::ostringstream os;
        os << "t_s," << cname << "," << vname << "\n";
        char buf[96];
        for (const auto& [t, prof] : profiles[k])
            for (std::size_t b = 0; b < prof.coord.size(); ++b) {
                std::snprintf(buf, sizeof buf, "%.6f,%.7g,%.7g\n", t, prof.coord[b], prof.value[b]);
                os << buf;
            }
        write_file_atomic(dir / "profiles" / (p.name + ".csv"), os.str());
    }
}

/// The shallow-water reference of every probe that uses it, sampled where the run sampled the
/// probe (for the plots): analytic.csv (t_s, <probe>_x_m) and profiles/<name>_analytic.csv.
void write_analytic(const fs::path& dir, const CaseConfig& cfg, const Derived& d,
                    const ProbeSet& probes, const std::vector<std::vector<Real>>& rows,
                    const ProfileSeries& profiles) {
    const Real H = d.scene.water_height;
    const shallow_water::DamBreak dam(H, std::min(d.scene.downstream_depth, 0.999 * H),
                                      d.scene.dam_x, cfg.g);
    const auto cols = probes.columns();
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < probes.series().size(); ++k)
        if (probes.series()[k].reference == "shallow_water") idx.push_back(k);
    char buf[64];
    if (!idx.empty()) {
        std::ostringstream os;
        os << "t_s";
        for (const std::size_t k : idx)
            os << "," << cols[k + 1];
        os << "\n";
        for (const auto& r : rows) {
            std::snprintf(buf, sizeof buf, "%.7f", r[0]);
            os << buf;
            for (std::size_t m = 0; m < idx.size(); ++m) {
                std::snprintf(buf, sizeof buf, ",%.7g", dam.front(r[0]));
                os << buf;
            }
            os << "\n";
        }
        write_file_atomic(dir / "analytic.csv", os.str());
    }
    for (std::size_t k = 0; k < probes.profiles().size(); ++k) {
        const ProbeConfig& p = probes.profiles()[k];
        if (p.reference != "shallow_water") continue;
        const auto [cname, vname] = probes.profile_columns(p);
        std::ostringstream os;
        os << "t_s," << cname << "," << vname << "\n";
        for (const auto& [t, prof] : profiles[k]) {
            if (t <= 0) continue;
            for (const Real c : prof.coord) {
                const auto st = dam.at(p.kind == ProbeKind::SurfaceProfile ? c : p.x, t);
                std::snprintf(buf, sizeof buf, "%.6f,%.7g,%.7g\n", t, c,
                              p.kind == ProbeKind::SurfaceProfile ? st.h : st.u);
                os << buf;
            }
        }
        write_file_atomic(dir / "profiles" / (p.name + "_analytic.csv"), os.str());
    }
}

/// Oscillation statistics (issue 4): every wall_pressure probe at every cut-off, and the field
/// statistics at the snapshot times.
nlohmann::json oscillation_json(const CaseConfig& cfg, const Derived& d, const ProbeSet& probes,
                                const std::vector<std::vector<Real>>& rows, Real t_reached,
                                const std::vector<Real>& field_t, const std::vector<Real>& spatial,
                                const std::vector<Real>& hydro) {
    using nlohmann::json;
    const Real scale = cfg.rho0 * cfg.g * d.scene.water_height;
    json out{{"normalised_by", "rho0 g H"}, {"scale_Pa", scale}};
    json sig = json::object();
    const Real fs = 1 / cfg.probe_interval;
    for (std::size_t k = 0; k < probes.series().size(); ++k) {
        const ProbeConfig& p = probes.series()[k];
        if (p.kind != ProbeKind::WallPressure || rows.size() < 32) continue;
        std::vector<double> v;
        for (const auto& r : rows)
            v.push_back(r[k + 1]);
        Real t0 = 0, t1 = t_reached;
        std::string how = "oscillation.window";
        if (cfg.osc_window.size() == 2) {
            t0 = cfg.osc_window[0];
            t1 = std::min(cfg.osc_window[1], t_reached);
        } else {
            t0 = oscillation::first_rise(v, fs, 20.0, scale);
            how = "from the first rise of the 20 Hz low-passed signal above 0.1 rho0 g H";
        }
        json list = json::array();
        if (t0 >= 0)
            for (const Real fc : cfg.osc_cutoffs_hz) {
                const auto st = oscillation::signal_stats(v, fs, fc, t0, t1, scale);
                list.push_back({{"fc_hz", fc},
                                {"window_s", {st.t0, st.t1}},
                                {"samples", st.samples},
                                {"noise_rms", st.noise_rms},
                                {"hf_fraction", st.hf_fraction},
                                {"tv_ratio", st.tv_ratio},
                                {"welch_segment_s", st.segment_s}});
            }
        sig[p.name] = {{"window", how}, {"stats", list}};
    }
    out["signals"] = sig;
    auto series = [](const std::vector<Real>& t, const std::vector<Real>& v) {
        double m = 0;
        for (const Real x : v)
            m += x;
        return json{{"t_s", t},
                    {"values", v},
                    {"mean", v.empty() ? 0.0 : m / static_cast<double>(v.size())}};
    };
    if (!spatial.empty()) out["spatial_noise"] = series(field_t, spatial);
    if (!hydro.empty()) out["hydrostatic_departure"] = series(field_t, hydro);
    return out;
}

/// Mechanical energy of the fluid (the last two probe columns, fluid_energy): initial, final
/// and the fraction lost. Without moving walls nothing puts energy in, so the loss is what
/// viscosity, impacts and the numerical dissipation of the scheme took (a remedy that damps the
/// flow, not only the noise, shows here).
nlohmann::json energy_json(const std::vector<std::vector<Real>>& rows) {
    if (rows.empty()) return nullptr;
    const auto total = [](const std::vector<Real>& r) { return r[r.size() - 2] + r.back(); };
    const double e0 = total(rows.front()), e1 = total(rows.back());
    double k_max = 0;
    for (const auto& r : rows)
        k_max = std::max(k_max, static_cast<double>(r[r.size() - 2]));
    return {{"initial_J_per_m", e0},
            {"final_J_per_m", e1},
            {"kinetic_max_J_per_m", k_max},
            {"lost_fraction", e0 > 0 ? (e0 - e1) / e0 : 0.0},
            {"t_final_s", rows.back()[0]}};
}

namespace {
/// The comparison of series probe p's values v at times t with the measured series of its
/// reference file; adds the peak, arrival and low-passed errors to e.
validation::SeriesError measured_series_error(const CaseConfig& cfg, const ProbeConfig& p,
                                              const std::vector<Real>& t,
                                              const std::vector<Real>& v, Real t_max, Real norm,
                                              nlohmann::json& e) {
    using nlohmann::json;
    const auto ref = validation::read_reference((fs::path(cfg.case_dir) / p.reference).string(),
                                                p.reference_t_scale, p.reference_value_scale,
                                                cfg.reference_time_origin);
    const validation::SeriesError s =
        validation::compare_series(t, v, ref, t_max, cfg.reference_lowpass_hz);
    e["lowpass_hz"] = cfg.reference_lowpass_hz;
    e["peak_ref"] = s.peak_ref;
    e["peak_sim"] = s.peak_sim;
    e["peak_error_rel"] = s.peak_ref != 0 ? (s.peak_sim - s.peak_ref) / s.peak_ref : 0.0;
    e["t_peak_ref_s"] = s.t_peak_ref;
    e["t_peak_sim_s"] = s.t_peak_sim;
    e["t_peak_error_s"] = s.t_peak_sim - s.t_peak_ref;
    e["arrival_ref_s"] = s.arrival_ref;
    e["arrival_sim_s"] = s.arrival_sim;
    e["arrival_error_s"] = (s.arrival_ref >= 0 && s.arrival_sim >= 0)
                               ? json(s.arrival_sim - s.arrival_ref)
                               : json(nullptr);
    e["first_peak_ref"] = s.first_peak_ref;
    e["first_peak_sim"] = s.first_peak_sim;
    e["first_peak_error_rel"] =
        s.first_peak_ref > 0 ? (s.first_peak_sim - s.first_peak_ref) / s.first_peak_ref : 0.0;
    e["rmse_lowpass"] = s.rmse_lowpass;
    e["rmse_lowpass_over_norm"] = s.rmse_lowpass / norm;
    return s;
}

/// The error of series probe p (values v at times t) against its reference: the shallow-water
/// front, or a measured series; a reference that cannot be read or compared gives "error".
nlohmann::json series_error_json(const CaseConfig& cfg, const ProbeConfig& p,
                                 const std::vector<Real>& t, const std::vector<Real>& v,
                                 const shallow_water::DamBreak& dam, Real H, Real t_max) {
    using nlohmann::json;
    const Real norm = p.kind == ProbeKind::WallPressure ? cfg.rho0 * cfg.g * H : H;
    json e{{"reference", p.reference},
           {"normalised_by", p.kind == ProbeKind::WallPressure ? "rho0 g H" : "H"},
           {"norm", norm}};
    try {
        validation::SeriesError s;
        if (p.reference == "shallow_water") {
            s = validation::compare_front(t, v, dam, t_max);
            e["solution"] = dam.wet() ? "Stoker 1957" : "Ritter 1892";
        } else {
            s = measured_series_error(cfg, p, t, v, t_max, norm, e);
        }
        e["points"] = s.n;
        e["window_s"] = {s.t0, s.t1};
        e["rmse"] = s.rmse;
        e["rmse_over_norm"] = s.rmse / norm;
    } catch (const std::exception& ex) {
        e["error"] = ex.what();
    }
    return e;
}

/// The error of profile probe p (its profiles at each time) against the shallow-water solution.
nlohmann::json profile_error_json(const CaseConfig& cfg, const ProbeConfig& p,
                                  const std::vector<std::pair<Real, Profile>>& series,
                                  const shallow_water::DamBreak& dam, Real H) {
    using nlohmann::json;
    json e{{"reference", "shallow_water"},
           {"solution", dam.wet() ? "Stoker 1957" : "Ritter 1892"},
           {"kind", std::string(name_of(kProbeKinds, p.kind))},
           {"norm", H}};
    json times = json::array();
    for (const auto& [tk, prof] : series) {
        if (tk <= 0) continue;
        const validation::ProfileError pe =
            p.kind == ProbeKind::SurfaceProfile
                ? validation::compare_surface(prof, dam, H, tk)
                : validation::compare_velocity(prof, p.x, dam, H, tk, cfg.spacing);
        times.push_back({{"t_s", tk},
                         {"rmse", pe.rmse},
                         {"rmse_over_H", pe.rmse / H},
                         {"points", pe.n},
                         {"valid", pe.valid},
                         {"x_window_m", {pe.x_lo, pe.x_hi}}});
    }
    e["times"] = times;
    return e;
}
}  // namespace

/// Errors of every probe with a reference (issue 3): series against measured CSV files, fronts
/// and profiles against the shallow-water solution of the scene. Normalised by the reservoir
/// depth H (pressure by rho0 g H).
nlohmann::json errors_json(const CaseConfig& cfg, const Derived& d, const ProbeSet& probes,
                           const std::vector<std::vector<Real>>& rows,
                           const ProfileSeries& profiles, Real t_reached) {
    using nlohmann::json;
    json out = json::object();
    const Real H = d.scene.water_height;
    const Real t_max = std::min(cfg.reference_t_max.value_or(cfg.t_end), t_reached);
    const shallow_water::DamBreak dam(H, std::min(d.scene.downstream_depth, 0.999 * H),
                                      d.scene.dam_x, cfg.g);
    std::vector<Real> t;
    for (const auto& r : rows)
        t.push_back(r[0]);
    for (std::size_t k = 0; k < probes.series().size(); ++k) {
        const ProbeConfig& p = probes.series()[k];
        if (p.reference.empty()) continue;
        std::vector<Real> v;
        for (const auto& r : rows)
            v.push_back(r[k + 1]);
        out[p.name] = series_error_json(cfg, p, t, v, dam, H, t_max);
    }
    for (std::size_t k = 0; k < probes.profiles().size(); ++k) {
        const ProbeConfig& p = probes.profiles()[k];
        if (p.reference != "shallow_water") continue;
        out[p.name] = profile_error_json(cfg, p, profiles[k], dam, H);
    }
    return out;
}

}  // namespace wcmps
