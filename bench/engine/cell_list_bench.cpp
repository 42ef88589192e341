// SPDX-License-Identifier: MIT
// Morton keys, the counting sort with the permutation of every field, the cell-list build, and
// what the sort buys: the number-density pass over particles stored in random order (cells
// listed by index), in Morton order and in row-major cell order (issue 5).
#include "bench/support/fixtures.hpp"
#include "engine/cell_list.hpp"
#include "kernels/number_density.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace wcmps::bench {

static void BM_MortonKeys(benchmark::State& state) {
    Block b(static_cast<Index>(state.range(0)), Order::Morton);
    Threads t(static_cast<int>(state.range(1)));
    std::vector<Index> rank(static_cast<std::size_t>(b.size()));
    const Real* x = b.x();
    const Real* y = b.y();
    const CellGrid& g = b.grid;
    const Index n = b.size();
    Index* r = rank.data();
    for (auto _ : state) {
#pragma omp parallel for default(none) firstprivate(n, x, y, r) shared(g) schedule(static)
        for (Index i = 0; i < n; ++i)
            r[i] = g.rank_of(x[i], y[i]);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), 0);
}

static void BM_SortPermuteAndCellList(benchmark::State& state) {
    // keys + stable counting sort + permutation of every persistent field + stencil ranges;
    // the particles are shuffled before every iteration so that the sort has real work.
    Block b(static_cast<Index>(state.range(0)), Order::Morton);
    Threads t(static_cast<int>(state.range(1)));
    std::vector<Index> shuffle(static_cast<std::size_t>(b.size()));
    std::iota(shuffle.begin(), shuffle.end(), 0);
    std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(3));
    for (auto _ : state) {
        state.PauseTiming();
        b.store.reorder(shuffle);
        state.ResumeTiming();
        b.cells.sort_and_build(b.grid, b.store, b.store.data(RealField::X),
                               b.store.data(RealField::Y));
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), 0);
}

static void BM_PermuteAllFields(benchmark::State& state) {
    Block b(static_cast<Index>(state.range(0)), Order::Morton);
    Threads t(static_cast<int>(state.range(1)));
    std::vector<Index> perm(static_cast<std::size_t>(b.size()));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(4));
    for (auto _ : state) {
        b.store.reorder(perm);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), 0);
}

namespace {
/// Number density over particles in storage order `order`: Morton and row-major run the
/// engine's kernel on sorted particles; Random keeps the particles shuffled and lists each
/// cell's members by index (a classic linked-cell list without sorting).
struct Unsorted {
    std::vector<Index> start, items, cell_of;
};
Unsorted index_cells(const Block& b) {
    Unsorted u;
    const Index nc = b.grid.num_cells();
    u.start.assign(static_cast<std::size_t>(nc) + 1, 0);
    u.cell_of.resize(static_cast<std::size_t>(b.size()));
    for (Index i = 0; i < b.size(); ++i) {
        u.cell_of[static_cast<std::size_t>(i)] = b.grid.rank_of(b.x()[i], b.y()[i]);
        ++u.start[static_cast<std::size_t>(u.cell_of[static_cast<std::size_t>(i)]) + 1];
    }
    for (Index c = 0; c < nc; ++c)
        u.start[static_cast<std::size_t>(c) + 1] += u.start[static_cast<std::size_t>(c)];
    u.items.resize(static_cast<std::size_t>(b.size()));
    std::vector<Index> fill(u.start.begin(), u.start.end() - 1);
    for (Index i = 0; i < b.size(); ++i)
        u.items[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(u.cell_of[static_cast<std::size_t>(i)])]++)] = i;
    return u;
}
}  // namespace

static void BM_NumberDensityByOrder(benchmark::State& state) {
    const auto order = static_cast<Order>(state.range(2));
    Block b(static_cast<Index>(state.range(0)), order == Order::Random ? Order::Morton : order);
    Threads t(static_cast<int>(state.range(1)));
    if (order != Order::Random) {
        for (auto _ : state) {
            kernels::number_density(b.size(), b.x(), b.y(), b.cells.view(), b.w, b.out_a.data());
            benchmark::ClobberMemory();
        }
    } else {
        std::vector<Index> shuffle(static_cast<std::size_t>(b.size()));
        std::iota(shuffle.begin(), shuffle.end(), 0);
        std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(5));
        b.store.reorder(shuffle);
        const Unsorted u = index_cells(b);
        const Real* x = b.x();
        const Real* y = b.y();
        Real* out = b.out_a.data();
        const Index n = b.size();
        const kernels::CubicWeight w = b.w;
        const CellGrid& g = b.grid;
        for (auto _ : state) {
#pragma omp parallel for default(none) firstprivate(n, x, y, out, w) shared(u, g) schedule(static)
            for (Index i = 0; i < n; ++i) {
                Real acc = 0;
                for (const Index s : g.stencil_ranks(u.cell_of[static_cast<std::size_t>(i)]))
                    for (Index k = u.start[static_cast<std::size_t>(s)];
                         k < u.start[static_cast<std::size_t>(s) + 1]; ++k) {
                        const Index j = u.items[static_cast<std::size_t>(k)];
                        const Real dx = x[j] - x[i], dy = y[j] - y[i];
                        acc += w.masked(dx * dx + dy * dy);
                    }
                out[i] = acc;
            }
            benchmark::ClobberMemory();
        }
    }
    static const char* names[] = {"unsorted", "morton", "row-major"};
    state.SetLabel(names[state.range(2)]);
    set_rates(state, b.size(), b.pairs());
}

BENCHMARK(BM_MortonKeys)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SortPermuteAndCellList)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PermuteAllFields)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NumberDensityByOrder)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}, {0, 1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace wcmps::bench
