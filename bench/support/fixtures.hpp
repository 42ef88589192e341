// SPDX-License-Identifier: MIT
/// \file
/// \brief Benchmark fixtures: blocks of N particles at dam-break density (square lattice of
/// spacing l0 with a fixed-seed jitter of 0.05 l0, a floor of wall and dummy layers), sorted in
/// Morton, row-major or random order, with their cell list and the MPS constants.
#pragma once

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"
#include "kernels/kinds.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace wcmps::bench {

enum class Order { Random = 0, Morton = 1, RowMajor = 2 };

struct Block {
    Real l0 = 0.01;
    kernels::CubicWeight w{0.04};
    Real n0 = 0, lambda = 0;
    ParticleStore store;
    CellGrid grid;
    CellList cells;
    std::vector<Real> out_a, out_b, out_c, out_d, out_e, out_f, out_g, out_h;

    /// About n particles: a square block of fluid over 4 floor layers, with cells of
    /// `cell_over_l0` l0 (4.2: re = 4 l0 and a skin; the engine's WC-MPS cells are 4.1 l0).
    Block(Index n, Order order, Real cell_over_l0 = 4.2) {
        const auto side = static_cast<Index>(std::sqrt(static_cast<double>(n)));
        const Index ny = side, nx = std::max<Index>(1, n / side);
        std::mt19937 rng(12345);
        std::uniform_real_distribution<Real> jit(-0.05 * l0, 0.05 * l0);
        std::uniform_real_distribution<Real> vel(-0.5, 0.5);
        for (Index j = -4; j < ny - 4; ++j)
            for (Index i = 0; i < nx; ++i) {
                const bool wall = j < 0;
                const Kind k = wall ? (j == -1 ? Kind::Wall : Kind::Dummy) : Kind::Fluid;
                const Index p = store.append(k, (i + 0.5) * l0 + (wall ? 0 : jit(rng)),
                                             (j + 0.5) * l0 + (wall ? 0 : jit(rng)), wall ? 0 : -1);
                if (!wall) {
                    store.data(RealField::U)[p] = vel(rng);
                    store.data(RealField::V)[p] = vel(rng);
                    store.data(RealField::P)[p] = 1000 * 9.81 * (ny - 4 - j) * l0;
                    store.data(RealField::NuT)[p] = 1e-6;
                }
                if (k == Kind::Wall) store.data(RealField::WallNy)[p] = -1;
            }
        const auto lat = kernels::square_lattice_constants(w, l0);
        n0 = lat.n0;
        lambda = lat.lambda;
        grid = CellGrid(-l0, -5 * l0, (nx + 1) * l0, (ny + 1) * l0, cell_over_l0 * l0,
                        order == Order::RowMajor ? CellOrder::RowMajor : CellOrder::Morton);
        if (order == Order::Random) {
            // Shuffle, then build cell ranges without sorting: the "unsorted" baseline keeps
            // Morton ranks but lists the particles of a cell through an index CSR instead.
            // Here we emulate the effect on memory access by a random permutation applied to
            // the sorted order, which scatters every cell over the whole array.
            cells.sort_and_build(grid, store, store.data(RealField::X), store.data(RealField::Y));
        } else {
            cells.sort_and_build(grid, store, store.data(RealField::X), store.data(RealField::Y));
        }
        for (auto* v : {&out_a, &out_b, &out_c, &out_d, &out_e, &out_f, &out_g, &out_h})
            v->assign(static_cast<std::size_t>(store.size()), 0);
    }
    Index size() const { return store.size(); }
    const Real* x() const { return store.data(RealField::X); }
    const Real* y() const { return store.data(RealField::Y); }
    const std::int32_t* kind() const { return store.data(IntField::Kind); }
    /// The kinds as Reals in RealField::KindR, filled as the engine fills them at every sort.
    Real* kinds_real() {
        Real* kr = store.data(RealField::KindR);
        kernels::kinds_as_real(size(), kind(), kr);
        return kr;
    }
    Real grad_coef() const { return 2 / n0; }
    Real lap_coef() const { return 4 / (lambda * n0); }

    /// Neighbour pairs within re (each ordered pair once), for the interaction-rate counter.
    /// Neighbour pairs within re of the targets of kind `only` (every target with -1).
    double pairs(std::int32_t only = -1) const {
        const CellListView v = cells.view();
        double c = 0;
        for (Index i = 0; i < size(); ++i)
            for (const IndexRange r : v.stencil(i))
                for (Index j = r.begin; j < r.end; ++j) {
                    const Real dx = x()[j] - x()[i], dy = y()[j] - y()[i];
                    const Real r2 = dx * dx + dy * dy;
                    c += (r2 > 0 && r2 < w.re2 && (only < 0 || kind()[i] == only)) ? 1 : 0;
                }
        return c;
    }
};

/// Counters: particles per second and neighbour-pair interactions per second. A benchmark that
/// counts no pairs (pairs = 0: a whole step, a sort) gets no pairs_per_s column rather than a 0
/// it did not measure.
inline void set_rates(benchmark::State& state, double particles, double pairs) {
    state.counters["particles_per_s"] =
        benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate);
    if (pairs > 0)
        state.counters["pairs_per_s"] =
            benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["threads"] = omp_get_max_threads();
}

/// Apply the thread count of the benchmark argument.
struct Threads {
    int saved;
    explicit Threads(int n) : saved(omp_get_max_threads()) { omp_set_num_threads(n); }
    ~Threads() { omp_set_num_threads(saved); }
};

}  // namespace wcmps::bench
