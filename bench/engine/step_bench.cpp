// SPDX-License-Identifier: MIT
// A whole WC-MPS step on the Zhou dam break scaled to N particles (l0 from N).
#include "bench/support/fixtures.hpp"
#include "engine/case_loader.hpp"
#include "engine/simulation.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace wcmps::bench {

static void BM_WholeStep(benchmark::State& state) {
    Threads t(static_cast<int>(state.range(1)));
    // Zhou: fluid area 0.72 m^2 and walls of about 4 x 11 m / l0: N ~ 0.72 / l0^2 + 44 / l0.
    const double n = static_cast<double>(state.range(0));
    const double l0 = (44 + std::sqrt(44.0 * 44 + 4 * 0.72 * n)) / (2 * n);
    CaseConfig c = load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml",
                                  {"particles.spacing=" + std::to_string(l0), "time.end=100"});
    Simulation sim(c);
    sim.keep_last_good(false);
    for (int k = 0; k < 20; ++k)
        sim.step();  // leave the lattice
    for (auto _ : state)
        sim.step();
    state.counters["particles"] = sim.particles().size();
    set_rates(state, sim.particles().size(), 0);
}
BENCHMARK(BM_WholeStep)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace wcmps::bench
