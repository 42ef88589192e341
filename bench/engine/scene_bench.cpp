// SPDX-License-Identifier: MIT
// Scenes with solids (engine/scene/, method.md §7): building one of N particles
// (BM_BuildScene), and a whole WC-MPS step on it (BM_WholeStepScene) beside the Zhou box of the
// same particle count (BM_WholeStep, step_bench.cpp).
#include "bench/support/fixtures.hpp"
#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"
#include "engine/simulation.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

namespace wcmps::bench {

namespace {
/// The Zhou tank with a triangular sill, a box and a pile in the channel, and a pool over the
/// sill that they clip: polygons, a box, a circle and water around them.
std::vector<std::string> obstacles() {
    return {
        "solids.sill.shape=polygon",     "solids.sill.points=[[1.8, 0.0], [2.1, 0.12], [2.4, 0.0]]",
        "solids.block.shape=box",        "solids.block.x_min=2.8",
        "solids.block.x_max=2.92",       "solids.block.y_min=0.0",
        "solids.block.y_max=0.16",       "solids.pile.shape=circle",
        "solids.pile.centre=[1.5, 0.3]", "solids.pile.radius=0.04",
        "water.pool.x_min=1.6",          "water.pool.x_max=3.22",
        "water.pool.y_max=0.1"};
}

/// The Zhou case with the obstacles at about N particles (l0 from N: fluid 0.72 + 0.16 m^2,
/// walls about 4 x 12 m / l0).
CaseConfig scene_case(double n, const std::string& precision) {
    const double l0 = (48 + std::sqrt(48.0 * 48 + 4 * 0.88 * n)) / (2 * n);
    std::vector<std::string> sets{"particles.spacing=" + std::to_string(l0), "time.end=100",
                                  "remedies.preset=none", "solver.precision=" + precision};
    for (const std::string& s : obstacles())
        sets.push_back(s);
    return load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml", sets);
}
}  // namespace

/// Building the scene (regions, wetted boundary, wall band, water clearance, dummy parents) of
/// about N particles on one thread.
static void BM_BuildScene(benchmark::State& state) {
    const CaseConfig c = scene_case(static_cast<double>(state.range(0)), "double");
    ParticleStore store;
    for (auto _ : state)
        build_scene(c, c.mps.re * c.spacing, 1e5, 1.18, store);
    state.counters["particles"] = store.size();
    set_rates(state, store.size(), 0);
}
BENCHMARK(BM_BuildScene)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

/// One step of plain WC-MPS on the scene with obstacles; range 1 threads, range 2 precision
/// (0 double, 1 single), as BM_WholeStep.
static void BM_WholeStepScene(benchmark::State& state) {
    Threads t(static_cast<int>(state.range(1)));
    Simulation sim(
        scene_case(static_cast<double>(state.range(0)), state.range(2) == 1 ? "single" : "double"));
    sim.keep_last_good(false);
    for (int k = 0; k < 20; ++k)
        sim.step();  // leave the lattice
    for (auto _ : state)
        sim.step();
    state.counters["particles"] = sim.particles().size();
    set_rates(state, sim.particles().size(), 0);
}
BENCHMARK(BM_WholeStepScene)
    ->ArgsProduct({{10000, 100000}, {1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace wcmps::bench
