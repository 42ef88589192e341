// SPDX-License-Identifier: MIT
#include "engine/driver/run.hpp"

#include "engine/analysis/oscillation.hpp"
#include "engine/analysis/probes.hpp"
#include "engine/case/loader.hpp"
#include "engine/driver/loads_report.hpp"
#include "engine/driver/output_folder.hpp"
#include "engine/driver/probe_recorder.hpp"
#include "engine/driver/resources.hpp"
#include "engine/driver/restart.hpp"
#include "engine/driver/run_messages.hpp"
#include "engine/driver/run_report.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/simulation.hpp"
#include "engine/stop.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <unistd.h>

namespace fs = std::filesystem;

namespace wcmps {

namespace {

/// The fields a snapshot holds: those the run computes (io::RealFieldMask).
io::RealFieldMask computed_fields(const CaseConfig& c) {
    io::RealFieldMask m = io::all_output_fields();
    auto off = [&m](RealField f) { m[static_cast<std::size_t>(f)] = false; };
    if (c.method != Method::Iisph) off(RealField::Rho);  // the SPH density of IISPH
    if (!(c.method == Method::Wcmps && c.remedies.pnd_continuity)) off(RealField::NC);
    if (!c.sps.enabled) off(RealField::NuT);
    return m;
}

/// The time loop of a run and its outputs: probes, snapshots, profiles, checkpoints, progress,
/// the summary, and where the results go at the end.
class RunDriver {
  public:
    RunDriver(const CaseConfig& cfg, const RunOptions& opt, Simulation& sim, OutputFolder& folder,
              const RestartSource* restart)
        : cfg_(cfg),
          opt_(opt),
          sim_(sim),
          folder_(folder),
          restart_(restart),
          probes_(cfg, sim.derived().scene),
          recorder_(folder.staging() / "probes.csv", probes_, cfg.probe_interval),
          fields_(computed_fields(cfg)),
          profiles_(probes_.profiles().size()),
          tty_(isatty(fileno(stderr)) != 0) {}

    RunResult run();

  private:
    enum class End { Completed, Interrupted, Failed };

    void start();
    void resume();
    Real next_event() const;
    End loop(Failure& failure);
    void after_step(double step_wall);
    void snapshot(const ParticleStore& s, Real t, long step, const std::string& name);
    void maybe_snapshot(bool force);
    void sample_profiles();
    void write_checkpoint();
    void write_xdmf();
    void progress(bool last) const;
    RunResult finish(End end, const Failure* failure);
    double elapsed() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }

    const CaseConfig& cfg_;
    const RunOptions& opt_;
    Simulation& sim_;
    OutputFolder& folder_;
    const RestartSource* restart_;
    const ProbeSet probes_;
    ProbeRecorder recorder_;
    const io::RealFieldMask fields_;
    std::vector<io::SnapshotEntry> snaps_;
    int snap_index_ = 0;
    Real next_snap_ = 0;
    // Field statistics of the pressure at every snapshot time (method.md §6, items 4 and 5).
    std::vector<Real> field_t_, spatial_, hydro_;
    ProfileSeries profiles_;
    long long particle_steps_ = 0;
    double wall_before_ = 0;  // wall time of the runs before a restart [s]
    std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
    double next_progress_ = 0, next_flush_ = 1, next_checkpoint_ = 0;
    bool tty_;
    std::string stopped_in_step_;  ///< where a stop request interrupted a step ("" if none)
};

void RunDriver::start() {
    recorder_.start(sim_.particles());
    maybe_snapshot(false);
}

void RunDriver::resume() {
    const nlohmann::json& rs = restart_->run_state;
    const nlohmann::json& rec = rs.at("recorder");
    recorder_.restore({rec.at("prev").get<std::vector<Real>>(), rec.at("prev_t").get<Real>(),
                       rec.at("next").get<long>()});
    io::read_checkpoint_probes(
        restart_->path, [this](const char* text, std::size_t n) { recorder_.append(text, n); });
    // The earlier snapshots stay listed, and are copied from the checkpoint's folder when they
    // are still there, so that the output folder holds the whole run.
    const fs::path from = fs::absolute(restart_->path).parent_path();
    for (const auto& e : rs.at("snaps")) {
        snaps_.push_back(
            {e[0].get<std::string>(), e[1].get<double>(), e[2].get<long>(), e[3].get<Index>()});
        std::error_code ec;
        if (fs::exists(from / snaps_.back().file))
            fs::copy_file(from / snaps_.back().file, folder_.staging() / snaps_.back().file,
                          fs::copy_options::overwrite_existing, ec);
    }
    snap_index_ = rs.at("snap_index").get<int>();
    next_snap_ = rs.at("next_snap").get<Real>();
    field_t_ = rs.at("field_t").get<std::vector<Real>>();
    spatial_ = rs.at("spatial").get<std::vector<Real>>();
    hydro_ = rs.at("hydro").get<std::vector<Real>>();
    const auto& pj = rs.at("profiles");
    for (std::size_t k = 0; k < profiles_.size() && k < pj.size(); ++k)
        for (const auto& e : pj[k])
            profiles_[k].emplace_back(e[0].get<Real>(), Profile{e[1].get<std::vector<Real>>(),
                                                                e[2].get<std::vector<Real>>()});
    particle_steps_ = rs.at("particle_steps").get<long long>();
    wall_before_ = rs.at("wall_s").get<double>();
}

Real RunDriver::next_event() const {
    // Output times the step lands on exactly: snapshots (k * interval below time.end) and the
    // profiles' times; the first one after now. Generated as the run goes, not listed.
    const Real t = sim_.time() + 1e-12;
    Real best = -1;
    if (cfg_.snapshots) {
        const Real dt = cfg_.snapshot_interval;
        auto k = static_cast<long long>(std::max<Real>(1, std::floor(t / dt)));
        while (static_cast<Real>(k) * dt <= t)
            ++k;
        while (k > 1 && static_cast<Real>(k - 1) * dt > t)
            --k;
        const Real e = static_cast<Real>(k) * dt;
        if (e < cfg_.t_end) best = e;
    }
    for (const ProbeConfig& p : probes_.profiles())
        for (const Real tk : p.times)
            if (tk > t && (best < 0 || tk < best)) best = tk;
    return best;
}

void RunDriver::snapshot(const ParticleStore& s, Real t, long step, const std::string& name) {
    const std::string file = "snapshots/" + name + ".h5";
    io::write_snapshot((folder_.staging() / file).string(), s, t, step, fields_);
    snaps_.push_back({file, t, step, s.size()});
}

void RunDriver::maybe_snapshot(bool force) {
    if (!cfg_.snapshots) return;
    if (sim_.time() >= next_snap_ - 1e-9 || force) {
        const Real rho_g = cfg_.rho0 * cfg_.g, H = sim_.derived().scene.water_height;
        field_t_.push_back(sim_.time());
        if (cfg_.osc_spatial)
            spatial_.push_back(oscillation::spatial_noise(sim_.particles(), sim_.cells().view(),
                                                          sim_.derived().re, rho_g * H));
        if (cfg_.osc_hydrostatic)
            hydro_.push_back(oscillation::hydrostatic_departure(sim_.particles(), rho_g, H,
                                                                sim_.derived().re, rho_g * H));
        char name[32];
        std::snprintf(name, sizeof name, "snap_%05d", snap_index_++);
        snapshot(sim_.particles(), sim_.time(), sim_.steps(), name);
        while (next_snap_ <= sim_.time() + 1e-9)
            next_snap_ += cfg_.snapshot_interval;
    }
}

void RunDriver::sample_profiles() {
    for (std::size_t k = 0; k < probes_.profiles().size(); ++k) {
        const ProbeConfig& p = probes_.profiles()[k];
        for (const Real tk : p.times)
            if (std::abs(sim_.time() - tk) <= 1e-9 * std::max<Real>(1, tk) &&
                (profiles_[k].empty() || profiles_[k].back().first != tk))
                profiles_[k].emplace_back(tk, probes_.evaluate_profile(p, sim_.particles()));
    }
}

void RunDriver::write_xdmf() {
    if (!snaps_.empty())
        io::write_xdmf((folder_.staging() / "particles.xdmf").string(), snaps_, fields_);
}

void RunDriver::write_checkpoint() {
    // The whole state (io/checkpoint.hpp), written under a temporary name and renamed.
    recorder_.flush();
    write_xdmf();
    io::Checkpoint c;
    c.time = sim_.time();
    c.step = sim_.steps();
    c.case_name = cfg_.name;
    c.case_toml = cfg_.toml_text;
    c.case_dir = cfg_.case_dir;
    c.sim_state = sim_.save_state();
    nlohmann::json sj = nlohmann::json::array();
    for (const io::SnapshotEntry& e : snaps_)
        sj.push_back({e.file, e.time, e.step, e.count});
    nlohmann::json pj = nlohmann::json::array();
    for (const auto& pk : profiles_) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& [tk, pr] : pk)
            a.push_back({tk, pr.coord, pr.value});
        pj.push_back(a);
    }
    const RecorderState rec = recorder_.state();
    const nlohmann::json rs = {
        {"recorder", {{"prev", rec.prev}, {"prev_t", rec.prev_t}, {"next", rec.next}}},
        {"snaps", sj},
        {"snap_index", snap_index_},
        {"next_snap", next_snap_},
        {"field_t", field_t_},
        {"spatial", spatial_},
        {"hydro", hydro_},
        {"profiles", pj},
        {"particle_steps", particle_steps_},
        {"wall_s", wall_before_ + elapsed()}};
    c.run_state = rs.dump();
    c.particles.copy_state_from(sim_.particles());
    c.probes_file = recorder_.path().string();
    c.probes_bytes = static_cast<std::uint64_t>(recorder_.bytes());
    try {
        io::write_checkpoint((folder_.staging() / "checkpoint.h5").string(), c);
    } catch (const io::CheckpointError& e) {
        throw OutputError(e.what());
    }
}

void RunDriver::progress(bool last) const {
    print_progress(sim_, cfg_, elapsed(), particle_steps_, tty_, last);
}

void RunDriver::after_step(double step_wall) {
    recorder_.after_step(sim_.particles(), sim_.time());
    sample_profiles();
    maybe_snapshot(false);
    // A step that takes more than a quarter of a second is made interruptible (a stop request
    // then takes effect inside it, Simulation::set_interruptible); shorter ones end first.
    sim_.set_interruptible(step_wall > 0.25);
    const double w = elapsed();
    if (!opt_.quiet && w >= next_progress_) {
        progress(false);
        next_progress_ = w + opt_.progress_interval_s;
    }
    if (w >= next_flush_) {
        recorder_.flush();
        next_flush_ = w + 1.0;
    }
    const bool by_steps = cfg_.checkpoint_steps > 0 && sim_.steps() % cfg_.checkpoint_steps == 0;
    const bool by_wall = cfg_.checkpoint_wall_interval > 0 && w >= next_checkpoint_;
    if (by_steps || by_wall) {
        write_checkpoint();
        if (by_wall) next_checkpoint_ = w + cfg_.checkpoint_wall_interval;
    }
}

RunDriver::End RunDriver::loop(Failure& failure) {
    try {
        while (sim_.time() < cfg_.t_end * (1 - 1e-12)) {
            if (stop_requested()) return End::Interrupted;
            const Index n = sim_.particles().size();
            sim_.set_stop(next_event());
            const double w0 = elapsed();
            sim_.step();
            particle_steps_ += n;
            after_step(elapsed() - w0);
        }
        return End::Completed;
    } catch (const StopRequested& e) {
        stopped_in_step_ = e.what();  // the step was rolled back to its start
        return End::Interrupted;
    } catch (const SimulationFailure& e) {
        failure = e.failure();
        return End::Failed;
    }
}

RunResult RunDriver::run() {
    if (restart_)
        resume();
    else
        start();
    sample_profiles();  // profiles at t = 0 (a restart has them already)
    next_progress_ = opt_.progress_interval_s;
    next_checkpoint_ = cfg_.checkpoint_wall_interval;
    Failure failure;
    const End end = loop(failure);
    if (end == End::Failed) return finish(end, &failure);
    write_checkpoint();  // the end state (continue with a later time.end), or the interruption's
    // The state reached, as a snapshot too (after the checkpoint, whose list of snapshots is
    // the uninterrupted run's).
    if (!snaps_.empty() && snaps_.back().step != sim_.steps()) maybe_snapshot(true);
    if (!opt_.quiet) progress(true);
    return finish(end, nullptr);
}

RunResult RunDriver::finish(End end, const Failure* failure) {
    RunResult result;
    if (failure) {
        if (!opt_.quiet && tty_) std::cerr << "\n";
        // The failed state is written too (for diagnosis), beside the last good one.
        try {
            snapshot(sim_.last_good(), sim_.last_good_time(), sim_.last_good_step(), "last_good");
            snapshot(sim_.particles(), sim_.time(), sim_.steps(), "failed_state");
        } catch (const std::exception& w) {
            std::cerr << "wcmps: could not write the last good snapshot: " << w.what() << "\n";
        }
    }
    recorder_.close();
    write_xdmf();
    const double wall = wall_before_ + elapsed();
    const fs::path& dir = folder_.staging();
    const std::vector<std::vector<Real>> rows = read_probe_rows(dir / "probes.csv");
    write_profiles(dir, probes_, profiles_);
    write_analytic(dir, cfg_, sim_.derived(), probes_, rows, profiles_);
    const char* status = failure ? "failed" : end == End::Interrupted ? "interrupted" : "completed";
    auto summary = summary_json(sim_, cfg_, wall, particle_steps_, status, failure,
                                static_cast<int>(snaps_.size()));
    if (end == End::Interrupted)
        summary["run"]["stop"] = stopped_in_step_.empty()
                                     ? "between two steps"
                                     : stopped_in_step_ + "; the step was rolled back to its start";
    if (restart_)
        summary["run"]["restarted_from"] = {
            {"file", restart_->path}, {"t_s", restart_->ck.time}, {"step", restart_->ck.step}};
    summary["errors"] = errors_json(cfg_, sim_.derived(), probes_, rows, profiles_, sim_.time());
    summary["oscillation"] = oscillation_json(cfg_, sim_.derived(), probes_, rows, sim_.time(),
                                              field_t_, spatial_, hydro_);
    summary["energy"] = energy_json(rows);
    summary["loads"] = loads_json(probes_, rows);
    summary["snapshot_fields_omitted"] = nlohmann::json::array();
    for (int f = 0; f < kNumRealFields; ++f)
        if (kRealFieldInfo[f].role != FieldRole::Scratch && !fields_[static_cast<std::size_t>(f)])
            summary["snapshot_fields_omitted"].push_back(kRealFieldInfo[f].name);
    write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");

    const std::string earlier =
        fs::exists(folder_.final_dir())
            ? "; the earlier results in " + folder_.final_dir().string() + " are untouched"
            : "";
    if (failure) {
        result.out_dir = folder_.keep_as(".failed").string();
        result.exit_code = kExitBlowUp;
        result.message =
            "run stopped: " + failure->message +
            "; the last good state (t = " + printf_text("%.6g", sim_.last_good_time()) +
            " s) and the failed state are in " + result.out_dir + "/snapshots" + earlier;
        return result;
    }
    if (end == End::Interrupted) {
        result.out_dir = folder_.keep_as(".interrupted").string();
        result.exit_code = kExitInterrupted;
        result.message = "interrupted by signal " + std::to_string(stop_signal()) +
                         " at t = " + printf_text("%.6g", sim_.time()) + " s (step " +
                         std::to_string(sim_.steps()) + "); the results so far are in " +
                         result.out_dir + earlier + "; continue with --restart " + result.out_dir +
                         "/checkpoint.h5";
        return result;
    }
    folder_.commit();
    result.out_dir = folder_.final_dir().string();
    if (!opt_.quiet) print_done(sim_, wall, particle_steps_, result.out_dir);
    return result;
}

}  // namespace

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
    // The handlers first: the set-up of a large scene can take seconds, and a stop is honoured
    // there too.
    const StopSignals signals;
    // A restart: the checkpoint must be readable and of this case before anything is written.
    std::optional<RestartSource> restart;
    if (!opt.restart.empty()) restart = read_restart(opt.restart, cfg);
    // What the run takes, before anything is allocated or written.
    const ResourceEstimate est = estimate_resources(cfg);
    const ResourceLimits lim = resource_limits(cfg, fs::absolute(opt.out_dir).parent_path());
    check_resources(cfg, est, lim);
    OutputFolder folder(opt.out_dir, {{fs::path(cfg.case_dir), "the case folder"}},
                        "written by wcmps: a run of case " + cfg.name +
                            " (this folder may be replaced by the next run into it)\n");
    try {
        Simulation sim(cfg);
        const bool longer = restart && restore_from_checkpoint(sim, *restart);
        if (!opt.quiet) {
            print_banner(sim, cfg, est, lim, folder);
            std::cerr << "  working folder " << folder.staging().string() << "\n";
            if (restart)
                std::cerr << "  restarting from " << opt.restart << " at t = " << sim.time()
                          << " s (step " << sim.steps() << ")"
                          << (longer ? "; the channel is longer than the checkpoint's "
                                       "(tank.truncate with a later time.end): its new part "
                                       "starts at rest"
                                     : "")
                          << "\n";
        }
        write_file_atomic(folder.staging() / "case.toml", cfg.toml_text);
        RunDriver driver(cfg, opt, sim, folder, restart ? &*restart : nullptr);
        return driver.run();
    } catch (const StopRequested&) {
        folder.discard();
        return {kExitInterrupted, "",
                "interrupted by signal " + std::to_string(stop_signal()) +
                    " during the set-up: nothing was written"};
    } catch (const CaseError&) {
        folder.discard();
        throw;
    } catch (const OutputError& e) {
        throw OutputError(std::string(e.what()) + "; the run's files so far are in " +
                          folder.staging().string());
    }
}

}  // namespace wcmps
