// SPDX-License-Identifier: MIT
// Morton sort (counting sort by cell rank + permutation of every field) and cell-list build.
#include "bench/support/fixtures.hpp"

#include <benchmark/benchmark.h>

namespace wcmps::bench {

static void BM_SortAndCellList(benchmark::State& state) {
    Block b(static_cast<Index>(state.range(0)), Order::Morton);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        b.cells.sort_and_build(b.grid, b.store, b.store.data(RealField::X),
                               b.store.data(RealField::Y));
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), 0);
}
BENCHMARK(BM_SortAndCellList)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace wcmps::bench
