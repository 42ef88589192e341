// SPDX-License-Identifier: MIT
#include "engine/driver/run_messages.hpp"

#include "engine/driver/run.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace wcmps {

std::string printf_text(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string duration_text(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    if (s >= 100 * 86400.0) return "> 100 days";
    const long t = std::lround(s);
    char buf[48];
    if (t >= 86400)
        std::snprintf(buf, sizeof buf, "%ld d %02ld:%02ld:%02ld", t / 86400, (t / 3600) % 24,
                      (t / 60) % 60, t % 60);
    else if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
    return buf;
}

std::string threads_line() {
    const int threads = omp_get_max_threads(), cores = usable_cores();
    const char* env = std::getenv("OMP_NUM_THREADS");
    std::string s = std::to_string(threads) + (threads == 1 ? " thread" : " threads") +
                    (env && *env ? " (OMP_NUM_THREADS)"
                                 : " (OMP_NUM_THREADS unset: the cores this process may run on)") +
                    " on " + std::to_string(cores) + (cores == 1 ? " core" : " cores");
    if (threads > cores)
        s += "\n  warning: more threads than cores: OpenMP's threads then wait for each other at "
             "every loop and the run is many times slower; set OMP_NUM_THREADS=" +
             std::to_string(cores);
    return s;
}

void print_banner(const Simulation& sim, const CaseConfig& cfg, const ResourceEstimate& e,
                  const ResourceLimits& lim, const OutputFolder& folder) {
    const Derived& d = sim.derived();
    const SceneInfo& s = d.scene;
    std::cerr << "wcmps: case " << cfg.name << " (" << cfg.source_path << ")\n"
              << "  particles: " << s.n_fluid << " fluid, " << s.n_wall << " wall, " << s.n_dummy
              << " dummy" << (s.n_gate ? " (" + std::to_string(s.n_gate) + " in the gate)" : "")
              << "; " << s.wall_layers << " wall layers (1 wall + " << s.wall_layers - 1
              << " dummy)\n"
              << "  method " << method_name(cfg.method) << " (" << precision_name(cfg.precision)
              << " precision: " << cfg.precision_reason << ")\n"
              << "  l0 = " << d.l0 << " m, re = " << printf_text("%.3g", d.re / d.l0)
              << " l0, n0 = " << printf_text("%.4f", d.n0)
              << ", lambda = " << printf_text("%.4f", d.lambda / (d.l0 * d.l0))
              << " l0^2 (lattice, " << d.lattice_neighbours << " neighbours)\n"
              << "  c0 = " << printf_text("%.3g", d.c0) << " m/s"
              << (d.c0_derived ? " (derived: 20 sqrt(gH))" : "")
              << ", B = " << printf_text("%.4g", d.stiffness) << " Pa, "
              << (std::isfinite(d.dt_acoustic)
                      ? "dt = " + printf_text("%.3g", d.dt_acoustic) +
                            " s (C = " + printf_text("%g", cfg.courant) + " acoustic limit)"
                      : "dt = C l0 / u_max (C = " + printf_text("%g", cfg.courant) +
                            ", no acoustic limit)")
              << ", end time " << cfg.t_end << " s: at least " << printf_text("%.0f", e.steps)
              << " steps\n"
              << "  " << threads_line() << "\n"
              << "  memory: about " << format_bytes(e.memory_bytes) << " of "
              << format_bytes(lim.memory_bytes) << " available (" << lim.memory_from
              << "); output: about " << format_bytes(e.output_bytes) << " ("
              << printf_text("%.0f", e.snapshots) << " snapshots, "
              << printf_text("%.0f", e.probe_rows) << " probe rows) of "
              << (lim.disk_bytes >= 0 ? format_bytes(lim.disk_bytes) : std::string("unknown"))
              << " free in " << lim.disk_at.string() << "\n"
              << "  results: " << folder.final_dir().string()
              << " when complete (a failed run goes to " << folder.sibling(".failed").string()
              << ", an interrupted one to " << folder.sibling(".interrupted").string()
              << "; earlier results stay untouched until then)\n";
    if (!s.truncation_note.empty()) std::cerr << "  " << s.truncation_note << "\n";
    if (s.bodies.size() > 1) {
        std::cerr << "  bodies:";
        for (const BodyInfo& b : s.bodies)
            std::cerr << " " << b.id << " " << b.name << (b.moving ? " (moving)" : "")
                      << (&b == &s.bodies.back() ? "" : ",");
        std::cerr << "\n";
    }
    for (const std::string& note : s.notes)
        std::cerr << "  " << note << "\n";
}

void print_progress(const Simulation& sim, const CaseConfig& cfg, double wall,
                    long long particle_steps, bool tty, bool last) {
    const double w = wall;
    const double frac = sim.time() / cfg.t_end;
    const double eta = frac > 0 ? w * (1 - frac) / frac : NAN;
    std::cerr << (tty ? "\r" : "") << "  t = " << printf_text("%.4f", sim.time()) << " s ("
              << printf_text("%5.1f", 100 * frac) << " %)  step " << sim.steps() << "  dt "
              << printf_text("%.3e", sim.last_dt()) << " s  "
              << printf_text("%.2f", w > 0 ? static_cast<double>(particle_steps) / w / 1e6 : 0.0)
              << " M particle-steps/s  ETA " << duration_text(eta) << "  elapsed "
              << duration_text(w) << (tty && !last ? "   " : "\n") << std::flush;
}

void print_done(const Simulation& sim, double wall, long long particle_steps,
                const std::string& out_dir) {
    std::cerr << "wcmps: done in " << printf_text("%.1f", wall) << " s, "
              << printf_text("%.2f",
                             wall > 0 ? static_cast<double>(particle_steps) / wall / 1e6 : 0.0)
              << " M particle-steps/s, peak density error "
              << printf_text("%.3g", sim.peak_density_error())
              << (sim.lost().empty()
                      ? std::string()
                      : "; " + std::to_string(sim.lost().size()) +
                            " particle(s) left the tank and were removed (summary.json: "
                            "run.lost)")
              << "; results in " << out_dir << "\n";
}

}  // namespace wcmps
