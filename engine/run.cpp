// SPDX-License-Identifier: MIT
#include "engine/run.hpp"

#include "engine/case_loader.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/oscillation.hpp"
#include "engine/probes.hpp"
#include "engine/simulation.hpp"
#include "engine/validation.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace wcmps {

namespace {

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string hms(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
    return buf;
}

nlohmann::json toml_to_json(const std::string& toml_text) {
    const toml::table t = toml::parse(toml_text);
    std::ostringstream os;
    os << toml::json_formatter{t};
    return nlohmann::json::parse(os.str());
}

void write_text_atomic(const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, path);
}

/// Probe rows at a uniform interval, linearly interpolated between time steps.
class ProbeRecorder {
  public:
    ProbeRecorder(const fs::path& path, const ProbeSet& probes, Real interval)
        : probes_(probes), interval_(interval) {
        file_ = std::fopen(path.string().c_str(), "w");
        if (!file_) throw std::runtime_error("cannot write " + path.string());
        const auto cols = probes.columns();
        for (std::size_t k = 0; k < cols.size(); ++k)
            std::fprintf(file_, "%s%s", k ? "," : "", cols[k].c_str());
        std::fprintf(file_, "\n");
    }
    ~ProbeRecorder() {
        if (file_) std::fclose(file_);
    }
    ProbeRecorder(const ProbeRecorder&) = delete;
    ProbeRecorder& operator=(const ProbeRecorder&) = delete;

    void start(const ParticleStore& s) {
        prev_t_ = 0;
        prev_ = probes_.evaluate(s);
        row(0, prev_);
        next_ = 1;
    }
    void after_step(const ParticleStore& s, Real t) {
        std::vector<Real> cur = probes_.evaluate(s);
        while (static_cast<Real>(next_) * interval_ <= t * (1 + 1e-12)) {
            const Real ts = static_cast<Real>(next_) * interval_;
            const Real a = t > prev_t_ ? (ts - prev_t_) / (t - prev_t_) : Real(1);
            std::vector<Real> v(cur.size());
            for (std::size_t k = 0; k < cur.size(); ++k)
                v[k] = prev_[k] + a * (cur[k] - prev_[k]);
            row(ts, v);
            ++next_;
        }
        prev_ = std::move(cur);
        prev_t_ = t;
    }
    void flush() { std::fflush(file_); }
    /// The recorder's state for a checkpoint, and its restoration (which rewrites the rows).
    nlohmann::json state() const {
        return {{"rows", rows_}, {"prev", prev_}, {"prev_t", prev_t_}, {"next", next_}};
    }
    void restore(const nlohmann::json& j) {
        prev_ = j.at("prev").get<std::vector<Real>>();
        if (prev_.size() + 1 != probes_.columns().size())
            throw std::runtime_error(
                "the checkpoint's probe rows have " + std::to_string(prev_.size()) +
                " values, this case's probes.csv has " +
                std::to_string(probes_.columns().size() - 1) +
                " columns after t_s (a checkpoint of another case or of an older engine)");
        prev_t_ = j.at("prev_t").get<Real>();
        next_ = j.at("next").get<long>();
        for (const auto& r : j.at("rows")) {
            const auto v = r.get<std::vector<Real>>();
            if (v.empty()) continue;
            row(v[0], std::vector<Real>(v.begin() + 1, v.end()));
        }
    }
    /// Every row written so far: t_s and one value per series probe.
    const std::vector<std::vector<Real>>& rows() const { return rows_; }

  private:
    void row(Real t, const std::vector<Real>& v) {
        std::fprintf(file_, "%.7f", t);
        for (const Real x : v)
            std::fprintf(file_, ",%.7g", x);
        std::fprintf(file_, "\n");
        rows_.emplace_back();
        rows_.back().push_back(t);
        rows_.back().insert(rows_.back().end(), v.begin(), v.end());
    }
    const ProbeSet& probes_;
    Real interval_;
    std::FILE* file_ = nullptr;
    std::vector<Real> prev_;
    Real prev_t_ = 0;
    long next_ = 0;
    std::vector<std::vector<Real>> rows_;
};

nlohmann::json summary_json(const Simulation& sim, const CaseConfig& cfg, double wall,
                            long long particle_steps, const std::string& status,
                            const Failure* failure, int snapshots) {
    using nlohmann::json;
    const Derived& d = sim.derived();
    json j;
    j["engine"] = {{"name", "wcmps"}, {"version", "0.1.0"}, {"method", "WC-MPS"}};
    j["status"] = status;
    j["case"] = {{"name", cfg.name},
                 {"description", cfg.description},
                 {"source", cfg.source_path},
                 {"case_dir", cfg.case_dir}};
    j["parameters"] = toml_to_json(cfg.toml_text);
    j["derived"] = {
        {"l0_m", d.l0},
        {"re_m", d.re},
        {"re_over_l0", cfg.re_over_l0},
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
    };
    j["particles"] = {{"fluid", d.scene.n_fluid},
                      {"wall", d.scene.n_wall},
                      {"dummy", d.scene.n_dummy},
                      {"gate", d.scene.n_gate},
                      {"total", d.scene.n_fluid + d.scene.n_wall + d.scene.n_dummy},
                      {"fluid_at_end", sim.count(Kind::Fluid)}};
    const double mass0 = d.scene.n_fluid * cfg.rho0 * d.l0 * d.l0;
    const double mass1 = sim.count(Kind::Fluid) * cfg.rho0 * d.l0 * d.l0;
    json lost = json::array();
    for (const LostParticle& p : sim.lost())
        lost.push_back(
            {{"id", p.id}, {"t_s", p.t}, {"x_m", p.x}, {"y_m", p.y}, {"reason", p.reason}});
    j["run"] = {
        {"steps", sim.steps()},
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
    const PhaseTimes& pt = sim.phase_times();
    j["phase_times_s"] = {{"sort_and_cell_list", pt.sort},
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
    const SolverStats& ss = sim.solver_stats();
    j["solver"] = {
        {"method", cfg.method == Method::Mps     ? "mps"
                   : cfg.method == Method::Iisph ? "iisph"
                                                 : "wcmps"},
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
    json probes = json::array();
    const ProbeSet ps(cfg, d.scene);
    const auto cols = ps.columns();
    for (std::size_t k = 0; k < ps.series().size(); ++k) {
        const ProbeConfig& p = ps.series()[k];
        probes.push_back({{"name", p.name},
                          {"column", cols[k + 1]},
                          {"reference", p.reference},
                          {"peer_file", p.peer_file},
                          {"reference_t_scale", p.reference_t_scale},
                          {"reference_value_scale", p.reference_value_scale}});
    }
    j["probes"] = probes;
    j["reference_time_origin_s"] = cfg.reference_time_origin;
    if (failure) {
        j["failure"] = {{"kind", failure->kind},
                        {"message", failure->message},
                        {"t_s", failure->t},
                        {"step", failure->step},
                        {"particle_id", failure->id},
                        {"x_m", failure->x},
                        {"y_m", failure->y},
                        {"last_good_snapshot", "snapshots/last_good.h5"},
                        {"last_good_time_s", sim.last_good_time()}};
    }
    j["outputs"] = {{"probes", "probes.csv"}, {"xdmf", "particles.xdmf"}, {"case", "case.toml"}};
    return j;
}

using ProfileSeries = std::vector<std::vector<std::pair<Real, Profile>>>;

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
        write_text_atomic(dir / "profiles" / (p.name + ".csv"), os.str());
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
        write_text_atomic(dir / "analytic.csv", os.str());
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
        write_text_atomic(dir / "profiles" / (p.name + "_analytic.csv"), os.str());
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
                const auto ref = validation::read_reference(
                    (fs::path(cfg.case_dir) / p.reference).string(), p.reference_t_scale,
                    p.reference_value_scale, cfg.reference_time_origin);
                s = validation::compare_series(t, v, ref, t_max, cfg.reference_lowpass_hz);
                e["lowpass_hz"] = cfg.reference_lowpass_hz;
                e["peak_ref"] = s.peak_ref;
                e["peak_sim"] = s.peak_sim;
                e["peak_error_rel"] =
                    s.peak_ref != 0 ? (s.peak_sim - s.peak_ref) / s.peak_ref : 0.0;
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
                    s.first_peak_ref > 0 ? (s.first_peak_sim - s.first_peak_ref) / s.first_peak_ref
                                         : 0.0;
                e["rmse_lowpass"] = s.rmse_lowpass;
                e["rmse_lowpass_over_norm"] = s.rmse_lowpass / norm;
            }
            e["points"] = s.n;
            e["window_s"] = {s.t0, s.t1};
            e["rmse"] = s.rmse;
            e["rmse_over_norm"] = s.rmse / norm;
        } catch (const std::exception& ex) {
            e["error"] = ex.what();
        }
        out[p.name] = e;
    }
    for (std::size_t k = 0; k < probes.profiles().size(); ++k) {
        const ProbeConfig& p = probes.profiles()[k];
        if (p.reference != "shallow_water") continue;
        json e{
            {"reference", "shallow_water"},
            {"solution", dam.wet() ? "Stoker 1957" : "Ritter 1892"},
            {"kind", p.kind == ProbeKind::SurfaceProfile ? "surface_profile" : "velocity_profile"},
            {"norm", H}};
        json times = json::array();
        for (const auto& [tk, prof] : profiles[k]) {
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
        out[p.name] = e;
    }
    return out;
}

void print_banner(const Simulation& sim, const CaseConfig& cfg) {
    const Derived& d = sim.derived();
    const SceneInfo& s = d.scene;
    std::cerr << "wcmps: case " << cfg.name << " (" << cfg.source_path << ")\n"
              << "  particles: " << s.n_fluid << " fluid, " << s.n_wall << " wall, " << s.n_dummy
              << " dummy" << (s.n_gate ? " (" + std::to_string(s.n_gate) + " in the gate)" : "")
              << "; " << s.wall_layers << " wall layers (1 wall + " << s.wall_layers - 1
              << " dummy)\n"
              << "  method "
              << (cfg.method == Method::Mps     ? "implicit MPS"
                  : cfg.method == Method::Iisph ? "IISPH"
                                                : "WC-MPS")
              << "; l0 = " << d.l0 << " m, re = " << fmt("%.3g", d.re / d.l0)
              << " l0, n0 = " << fmt("%.4f", d.n0)
              << ", lambda = " << fmt("%.4f", d.lambda / (d.l0 * d.l0)) << " l0^2 (lattice, "
              << d.lattice_neighbours << " neighbours)\n"
              << "  c0 = " << fmt("%.3g", d.c0) << " m/s"
              << (d.c0_derived ? " (derived: 20 sqrt(gH))" : "")
              << ", B = " << fmt("%.4g", d.stiffness) << " Pa, "
              << (std::isfinite(d.dt_acoustic)
                      ? "dt = " + fmt("%.3g", d.dt_acoustic) + " s (C = " + fmt("%g", cfg.courant) +
                            " acoustic limit)"
                      : "dt = C l0 / u_max (C = " + fmt("%g", cfg.courant) + ", no acoustic limit)")
              << ", end time " << cfg.t_end << " s, " << omp_get_max_threads() << " threads\n";
    if (s.truncated) std::cerr << "  " << s.truncation_note << "\n";
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_stop_signal(int sig) {
    g_signal = sig;
}

/// SIGINT and SIGTERM set a flag that the step loop reads (a checkpoint, then a clean end);
/// the previous handlers come back when the run ends.
class StopSignals {
  public:
    StopSignals() {
        g_signal = 0;
        struct sigaction sa {};
        sa.sa_handler = on_stop_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &old_int_);
        sigaction(SIGTERM, &sa, &old_term_);
    }
    ~StopSignals() {
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

  private:
    struct sigaction old_int_ {
    }, old_term_{};
};

/// The first line in which two texts differ (for the restart refusal).
std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream ia(a), ib(b);
    std::string la, lb;
    while (true) {
        const bool ga = static_cast<bool>(std::getline(ia, la));
        const bool gb = static_cast<bool>(std::getline(ib, lb));
        if (!ga && !gb) return "";
        if (!ga) la = "(nothing)";
        if (!gb) lb = "(nothing)";
        if (la != lb || !ga || !gb) return "checkpoint '" + la + "', this run '" + lb + "'";
    }
}

}  // namespace

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
    RunResult result;
    // A restart: the checkpoint must be readable and of this case before anything is written.
    std::optional<io::Checkpoint> ck;
    nlohmann::json run_state;
    if (!opt.restart.empty()) {
        try {
            ck = io::read_checkpoint(opt.restart);
        } catch (const io::CheckpointError& e) {
            throw CaseError(std::string("--restart: ") + e.what());
        }
        const CaseConfig orig =
            load_case_text(ck->case_toml, "<checkpoint " + opt.restart + ">", ck->case_dir);
        const std::string a = restart_signature(orig), b = restart_signature(cfg);
        if (a != b)
            throw CaseError("--restart: " + opt.restart + " is a checkpoint of another case ('" +
                            ck->case_name +
                            "') or of other settings; first difference: " + first_difference(a, b) +
                            " (only time.end, [output], [reference] and [oscillation] may change)");
        run_state = nlohmann::json::parse(ck->run_state);
    }
    const fs::path final_dir = fs::absolute(opt.out_dir).lexically_normal();
    const fs::path parent = final_dir.parent_path();
    std::error_code ec;
    fs::create_directories(parent, ec);
    const fs::path staging =
        parent / ("." + final_dir.filename().string() + ".partial-" + std::to_string(getpid()));
    fs::remove_all(staging, ec);
    if (!fs::create_directories(staging / "snapshots", ec) || ec) {
        result.exit_code = kExitIoError;
        result.message =
            "cannot create the output folder " + staging.string() + ": " + ec.message();
        return result;
    }

    Simulation sim(cfg);
    if (ck) {
        try {
            sim.restore_state(ck->particles, ck->sim_state);
        } catch (const std::exception& e) {
            // With tank.truncate the channel is cut where the front cannot reach by time.end,
            // so a later time.end can build other walls than the checkpoint's.
            fs::remove_all(staging, ec);
            throw CaseError(std::string("--restart: ") + e.what() +
                            (cfg.tank.truncate ? "; tank.truncate cuts the channel by time.end, "
                                                 "so restart with the original time.end (or "
                                                 "run with tank.truncate = false)"
                                               : ""));
        }
    }
    if (!opt.quiet) print_banner(sim, cfg);
    if (!opt.quiet) {
        std::cerr << "  working folder " << staging.string()
                  << " (renamed to the output folder at the end)\n";
        if (ck)
            std::cerr << "  restarting from " << opt.restart << " at t = " << sim.time()
                      << " s (step " << sim.steps() << ")\n";
    }
    write_text_atomic(staging / "case.toml", cfg.toml_text);

    const ProbeSet probes(cfg, sim.derived().scene);
    ProbeRecorder recorder(staging / "probes.csv", probes, cfg.probe_interval);
    if (ck)
        recorder.restore(run_state.at("recorder"));
    else
        recorder.start(sim.particles());

    std::vector<io::SnapshotEntry> snaps;
    auto snapshot = [&](const ParticleStore& s, Real t, long step, const std::string& name) {
        const std::string file = "snapshots/" + name + ".h5";
        io::write_snapshot((staging / file).string(), s, t, step);
        snaps.push_back({file, t, step, s.size()});
        io::write_xdmf((staging / "particles.xdmf").string(), snaps);
    };
    char name[32];
    int snap_index = 0;
    Real next_snap = 0;
    // Field statistics of the pressure at every snapshot time (method.md §6, items 4 and 5).
    const Real rho_g = cfg.rho0 * cfg.g, scale = rho_g * sim.derived().scene.water_height;
    std::vector<Real> field_t, spatial, hydro;
    auto maybe_snapshot = [&](bool force) {
        if (!cfg.snapshots) return;
        if (sim.time() >= next_snap - 1e-9 || force) {
            field_t.push_back(sim.time());
            if (cfg.osc_spatial)
                spatial.push_back(oscillation::spatial_noise(sim.particles(), sim.cells().view(),
                                                             sim.derived().re, scale));
            if (cfg.osc_hydrostatic)
                hydro.push_back(oscillation::hydrostatic_departure(sim.particles(), rho_g,
                                                                   sim.derived().scene.water_height,
                                                                   sim.derived().re, scale));
            std::snprintf(name, sizeof name, "snap_%05d", snap_index++);
            snapshot(sim.particles(), sim.time(), sim.steps(), name);
            while (next_snap <= sim.time() + 1e-9)
                next_snap += cfg.snapshot_interval;
        }
    };
    double wall_before = 0;  // wall time of the runs before a restart [s]
    long long particle_steps = 0;
    std::vector<std::vector<std::pair<Real, Profile>>> profiles(probes.profiles().size());
    if (ck) {
        // The earlier snapshots stay listed, and are copied from the checkpoint's folder when
        // they are still there, so that the output folder holds the whole run.
        const fs::path from = fs::absolute(opt.restart).parent_path();
        for (const auto& e : run_state.at("snaps")) {
            snaps.push_back(
                {e[0].get<std::string>(), e[1].get<double>(), e[2].get<long>(), e[3].get<Index>()});
            std::error_code cec;
            if (fs::exists(from / snaps.back().file))
                fs::copy_file(from / snaps.back().file, staging / snaps.back().file,
                              fs::copy_options::overwrite_existing, cec);
        }
        if (!snaps.empty()) io::write_xdmf((staging / "particles.xdmf").string(), snaps);
        snap_index = run_state.at("snap_index").get<int>();
        next_snap = run_state.at("next_snap").get<Real>();
        field_t = run_state.at("field_t").get<std::vector<Real>>();
        spatial = run_state.at("spatial").get<std::vector<Real>>();
        hydro = run_state.at("hydro").get<std::vector<Real>>();
        const auto& pj = run_state.at("profiles");
        for (std::size_t k = 0; k < profiles.size() && k < pj.size(); ++k)
            for (const auto& e : pj[k])
                profiles[k].emplace_back(e[0].get<Real>(), Profile{e[1].get<std::vector<Real>>(),
                                                                   e[2].get<std::vector<Real>>()});
        particle_steps = run_state.at("particle_steps").get<long long>();
        wall_before = run_state.at("wall_s").get<double>();
    } else {
        maybe_snapshot(false);
    }

    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    double next_progress = opt.progress_interval_s, next_flush = 1.0;
    double next_checkpoint = cfg.checkpoint_wall_interval;
    const bool tty = isatty(fileno(stderr));
    auto progress = [&](bool last) {
        const double w = elapsed();
        const double frac = sim.time() / cfg.t_end;
        const double eta = frac > 0 ? w * (1 - frac) / frac : NAN;
        std::cerr << (tty ? "\r" : "") << "  t = " << fmt("%.4f", sim.time()) << " s ("
                  << fmt("%5.1f", 100 * frac) << " %)  step " << sim.steps() << "  dt "
                  << fmt("%.3e", sim.last_dt()) << " s  "
                  << fmt("%.2f", w > 0 ? static_cast<double>(particle_steps) / w / 1e6 : 0.0)
                  << " M particle-steps/s  ETA " << hms(eta) << "  elapsed " << hms(w)
                  << (tty && !last ? "   " : "\n") << std::flush;
    };

    // Output times the step lands on exactly: snapshots and profiles.
    std::vector<Real> events;
    if (cfg.snapshots)
        for (long k = 1; static_cast<Real>(k) * cfg.snapshot_interval < cfg.t_end; ++k)
            events.push_back(static_cast<Real>(k) * cfg.snapshot_interval);
    for (const ProbeConfig& p : probes.profiles())
        events.insert(events.end(), p.times.begin(), p.times.end());
    std::sort(events.begin(), events.end());
    std::size_t next_event = 0;
    auto sample_profiles = [&] {
        for (std::size_t k = 0; k < probes.profiles().size(); ++k) {
            const ProbeConfig& p = probes.profiles()[k];
            for (const Real tk : p.times)
                if (std::abs(sim.time() - tk) <= 1e-9 * std::max<Real>(1, tk) &&
                    (profiles[k].empty() || profiles[k].back().first != tk))
                    profiles[k].emplace_back(tk, probes.evaluate_profile(p, sim.particles()));
        }
    };
    sample_profiles();  // profiles at t = 0

    // The whole state (io/checkpoint.hpp), written under a temporary name and renamed.
    auto write_checkpoint = [&] {
        io::Checkpoint c;
        c.time = sim.time();
        c.step = sim.steps();
        c.case_name = cfg.name;
        c.case_toml = cfg.toml_text;
        c.case_dir = cfg.case_dir;
        c.sim_state = sim.save_state();
        nlohmann::json sj = nlohmann::json::array();
        for (const io::SnapshotEntry& e : snaps)
            sj.push_back({e.file, e.time, e.step, e.count});
        nlohmann::json pj = nlohmann::json::array();
        for (const auto& pk : profiles) {
            nlohmann::json a = nlohmann::json::array();
            for (const auto& [tk, pr] : pk)
                a.push_back({tk, pr.coord, pr.value});
            pj.push_back(a);
        }
        const nlohmann::json rs = {{"recorder", recorder.state()},
                                   {"snaps", sj},
                                   {"snap_index", snap_index},
                                   {"next_snap", next_snap},
                                   {"field_t", field_t},
                                   {"spatial", spatial},
                                   {"hydro", hydro},
                                   {"profiles", pj},
                                   {"particle_steps", particle_steps},
                                   {"wall_s", wall_before + elapsed()}};
        c.run_state = rs.dump();
        c.particles.copy_state_from(sim.particles());
        io::write_checkpoint((staging / "checkpoint.h5").string(), c);
    };
    const StopSignals signals;
    bool interrupted = false;

    const Failure* failure = nullptr;
    Failure fail_copy;
    try {
        while (sim.time() < cfg.t_end * (1 - 1e-12)) {
            const Index n = sim.particles().size();
            while (next_event < events.size() && events[next_event] <= sim.time() + 1e-12)
                ++next_event;
            sim.set_stop(next_event < events.size() ? events[next_event] : Real(-1));
            sim.step();
            particle_steps += n;
            recorder.after_step(sim.particles(), sim.time());
            sample_profiles();
            maybe_snapshot(false);
            const double w = elapsed();
            if (!opt.quiet && w >= next_progress) {
                progress(false);
                next_progress = w + opt.progress_interval_s;
            }
            if (w >= next_flush) {
                recorder.flush();
                next_flush = w + 1.0;
            }
            const bool by_steps =
                cfg.checkpoint_steps > 0 && sim.steps() % cfg.checkpoint_steps == 0;
            const bool by_wall = cfg.checkpoint_wall_interval > 0 && w >= next_checkpoint;
            if (g_signal != 0) {
                write_checkpoint();
                interrupted = true;
                break;
            }
            if (by_steps || by_wall) {
                write_checkpoint();
                if (by_wall) next_checkpoint = w + cfg.checkpoint_wall_interval;
            }
        }
        if (!interrupted) write_checkpoint();  // the end state: continue with a later time.end
        if (!snaps.empty() && snaps.back().step != sim.steps()) maybe_snapshot(true);
        if (!opt.quiet) progress(true);
    } catch (const SimulationFailure& e) {
        fail_copy = e.failure();
        failure = &fail_copy;
        if (!opt.quiet && tty) std::cerr << "\n";
        // The failed state is written too (for diagnosis), beside the last good one.
        try {
            snapshot(sim.last_good(), sim.last_good_time(), sim.last_good_step(), "last_good");
            snapshot(sim.particles(), sim.time(), sim.steps(), "failed_state");
        } catch (const std::exception& w) {
            std::cerr << "wcmps: could not write the last good snapshot: " << w.what() << "\n";
        }
    }
    recorder.flush();
    const double wall = wall_before + elapsed();
    write_profiles(staging, probes, profiles);
    write_analytic(staging, cfg, sim.derived(), probes, recorder.rows(), profiles);
    auto summary = summary_json(sim, cfg, wall, particle_steps,
                                failure       ? "failed"
                                : interrupted ? "interrupted"
                                              : "completed",
                                failure, static_cast<int>(snaps.size()));
    if (ck)
        summary["run"]["restarted_from"] = {
            {"file", opt.restart}, {"t_s", ck->time}, {"step", ck->step}};
    summary["errors"] =
        errors_json(cfg, sim.derived(), probes, recorder.rows(), profiles, sim.time());
    summary["oscillation"] = oscillation_json(cfg, sim.derived(), probes, recorder.rows(),
                                              sim.time(), field_t, spatial, hydro);
    summary["energy"] = energy_json(recorder.rows());
    write_text_atomic(staging / "summary.json", summary.dump(2) + "\n");

    if (failure) {
        const fs::path failed = parent / (final_dir.filename().string() + ".failed");
        fs::remove_all(failed, ec);
        fs::rename(staging, failed, ec);
        result.exit_code = kExitBlowUp;
        result.out_dir = ec ? staging.string() : failed.string();
        result.message = failure->kind + ": " + failure->message;
        std::cerr << "wcmps: run stopped: " << failure->message << "\n"
                  << "wcmps: last good state (t = " << sim.last_good_time()
                  << " s) and the failed state are in " << result.out_dir
                  << "/snapshots; earlier results in " << final_dir.string() << " are untouched\n";
        return result;
    }
    // Swap the complete results into place; the previous ones are removed only afterwards.
    const fs::path old =
        parent / ("." + final_dir.filename().string() + ".old-" + std::to_string(getpid()));
    if (fs::exists(final_dir)) fs::rename(final_dir, old);
    fs::rename(staging, final_dir);
    fs::remove_all(old, ec);
    result.out_dir = final_dir.string();
    if (interrupted) {
        result.exit_code = kExitInterrupted;
        result.message = "interrupted by signal " + std::to_string(static_cast<int>(g_signal));
        std::cerr << "\nwcmps: interrupted (signal " << static_cast<int>(g_signal)
                  << ") at t = " << sim.time() << " s (step " << sim.steps()
                  << "); results so far in " << final_dir.string() << "; continue with --restart "
                  << (final_dir / "checkpoint.h5").string() << "\n";
        return result;
    }
    if (!opt.quiet)
        std::cerr << "wcmps: done in " << fmt("%.1f", wall) << " s, "
                  << fmt("%.2f", wall > 0 ? static_cast<double>(particle_steps) / wall / 1e6 : 0.0)
                  << " M particle-steps/s, peak density error "
                  << fmt("%.3g", sim.peak_density_error())
                  << (sim.lost().empty()
                          ? std::string()
                          : "; " + std::to_string(sim.lost().size()) +
                                " particle(s) left the tank and were removed (summary.json: "
                                "run.lost)")
                  << "; results in " << final_dir.string() << "\n";
    return result;
}

}  // namespace wcmps
