// SPDX-License-Identifier: MIT
// A whole WC-MPS step on the Zhou dam break scaled to N particles (l0 from N): plain WC-MPS
// (BM_WholeStep, BM_WholeStepMethod) and the case as shipped, with its quiet preset.
#include "bench/support/fixtures.hpp"
#include "engine/case/loader.hpp"
#include "engine/simulation.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace wcmps::bench {

/// One step of the Zhou case at N particles with the remedies preset `preset`; range 2: the
/// precision of the heavy passes (0 double, 1 single: solver.precision).
static void whole_step(benchmark::State& state, const std::string& preset) {
    Threads t(static_cast<int>(state.range(1)));
    // Zhou: fluid area 0.72 m^2 and walls of about 4 x 11 m / l0: N ~ 0.72 / l0^2 + 44 / l0.
    const double n = static_cast<double>(state.range(0));
    const double l0 = (44 + std::sqrt(44.0 * 44 + 4 * 0.72 * n)) / (2 * n);
    CaseConfig c = load_case_file(
        std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml",
        {"particles.spacing=" + std::to_string(l0), "time.end=100", "remedies.preset=" + preset,
         std::string("solver.precision=") + (state.range(2) == 1 ? "single" : "double")});
    Simulation sim(c);
    sim.keep_last_good(false);
    for (int k = 0; k < 20; ++k)
        sim.step();  // leave the lattice
    const PhaseTimes t0 = sim.phase_times();
    for (auto _ : state)
        sim.step();
    // The step's split [ms per step]: the heavy passes, the sort, and the rest.
    const PhaseTimes t1 = sim.phase_times();
    const double per =
        1e3 / static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
    const double vis = t1.viscous - t0.viscous, den = t1.density - t0.density,
                 grad = t1.gradient - t0.gradient, sort = t1.sort - t0.sort;
    state.counters["viscous_ms"] = vis * per;
    state.counters["density_ms"] = den * per;
    state.counters["gradient_ms"] = grad * per;
    state.counters["sort_ms"] = sort * per;
    state.counters["rest_ms"] = (t1.total() - t0.total() - vis - den - grad - sort) * per;
    state.counters["particles"] = sim.particles().size();
    set_rates(state, sim.particles().size(), 0);
}
/// Plain WC-MPS, the paper's scheme (and the kernels the rest of bench/ measures).
static void BM_WholeStep(benchmark::State& state) {
    whole_step(state, "none");
}
/// The Zhou case as shipped: remedies.preset = "quiet" (README, "The quiet preset").
static void BM_WholeStepQuiet(benchmark::State& state) {
    whole_step(state, "quiet");
}
static void BM_WholeStepMethod(benchmark::State& state) {
    // One time step of each method on the Zhou case at N particles (range 2: 0 WC-MPS,
    // 1 implicit MPS, 2 IISPH). The implicit methods take about 10x longer steps, so the
    // counter simulated_s_per_s (dt / wall time of a step) compares time to solution; the
    // implicit-MPS split into assembly, preconditioner and iterations is per step [s].
    Threads t(static_cast<int>(state.range(1)));
    const double n = static_cast<double>(state.range(0));
    const double l0 = (44 + std::sqrt(44.0 * 44 + 4 * 0.72 * n)) / (2 * n);
    const char* method[] = {"solver.method=wcmps", "solver.method=mps", "solver.method=iisph"};
    CaseConfig c = load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml",
                                  {"particles.spacing=" + std::to_string(l0), "time.end=100",
                                   method[state.range(2)], "remedies.preset=none"});
    Simulation sim(c);
    sim.keep_last_good(false);
    // A method that stops on this scene (IISPH at 10^5: its iteration cap in the first steps
    // of the collapse) is reported as a skipped benchmark with the engine's message.
    try {
        for (int k = 0; k < 20; ++k)
            sim.step();
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    const PhaseTimes t0 = sim.phase_times();
    const long s0 = sim.steps();
    const long long it0 = sim.solver_stats().iterations;
    double dt_sum = 0;
    for (auto _ : state) {
        try {
            sim.step();
        } catch (const std::exception& e) {
            state.SkipWithError(e.what());
            break;
        }
        dt_sum += sim.last_dt();
    }
    if (sim.steps() == s0) return;
    const double steps = static_cast<double>(sim.steps() - s0);
    const PhaseTimes& t1 = sim.phase_times();
    state.counters["particles"] = sim.particles().size();
    state.counters["simulated_s_per_s"] =
        benchmark::Counter(dt_sum / steps, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["solver_iterations"] =
        static_cast<double>(sim.solver_stats().iterations - it0) / steps;
    state.counters["ppe_assembly_s"] = (t1.ppe_assembly - t0.ppe_assembly) / steps;
    state.counters["ppe_preconditioner_s"] = (t1.ppe_setup - t0.ppe_setup) / steps;
    state.counters["ppe_iterations_s"] = (t1.ppe_solve - t0.ppe_solve) / steps;
    state.SetLabel(method[state.range(2)] + 14);
    set_rates(state, sim.particles().size(), 0);
}
BENCHMARK(BM_WholeStepMethod)
    ->ArgsProduct({{10000, 100000}, {1, 2}, {0, 1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_WholeStep)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_WholeStepQuiet)
    ->ArgsProduct({{10000, 100000}, {1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace wcmps::bench
