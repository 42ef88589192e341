// SPDX-License-Identifier: MIT
// Every neighbour kernel and pointwise operator of the step, at 1e3 to 1e6 particles, 1 and 2
// threads (issue 5). The number-density pass is the reference: the simplest neighbour pass.
#include "bench/support/fixtures.hpp"
#include "kernels/collision.hpp"
#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/kinds.hpp"
#include "kernels/number_density.hpp"
#include "kernels/pressure.hpp"
#include "kernels/viscous.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace wcmps::bench {

namespace {
/// The fixture of N = state.range(0) particles in the given cell order, kept (one per order)
/// between the benchmarks of the same N.
Block& block(benchmark::State& state, Order order = Order::Morton) {
    struct Cached {
        Index n = -1;
        std::unique_ptr<Block> block;
    };
    static Cached cache[3];
    Cached& c = cache[static_cast<int>(order)];
    const auto n = static_cast<Index>(state.range(0));
    if (c.n != n) {
        c.block = std::make_unique<Block>(n, order);
        c.n = n;
    }
    return *c.block;
}
}  // namespace

static void BM_NumberDensity(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::number_density(b.size(), b.x(), b.y(), b.cells.view(), b.w, b.out_a.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_NumberDensitySingle(benchmark::State& state) {
    // The number density in single precision (solver.precision = "single"): float copies of
    // the positions, culled blocks two per 16-lane vector.
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::number_density_single(b.size(), b.x(), b.y(), b.cells.view(), b.w, b.out_a.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

/// The simplest neighbour pass there is, in double and in single precision: the cubic weight
/// summed over the same candidates (the fixture's cell-list ranges) with one reduction per range
/// and nothing else, no block structure, no culling. It is the yardstick of every kernel of the
/// engine (issue 24: each kernel's time against it in the same run), and its single-precision
/// form says what 16 lanes of float per AVX-512 vector would be worth on the plainest pass.
/// Positions are copied to T once, outside the timing.
template <class T>
static void BM_SimplestPass(benchmark::State& state) {
    // Argument 2: the cell order, Morton (1, the engine's: up to 9 short ranges per stencil) or
    // row-major (2: three contiguous rows of three cells, the longest ranges a 3 x 3 stencil has).
    const auto order = static_cast<Order>(state.range(2));
    Block& b = block(state, order);
    Threads t(static_cast<int>(state.range(1)));
    const Index n = b.size();
    std::vector<T> x(b.x(), b.x() + n), y(b.y(), b.y() + n), out(static_cast<std::size_t>(n));
    const T re2 = static_cast<T>(b.w.re2), inv_re = static_cast<T>(b.w.inv_re);
    const CellListView v = b.cells.view();
    const T* px = x.data();
    const T* py = y.data();
    T* po = out.data();
    for (auto _ : state) {
#pragma omp parallel for default(none) firstprivate(n, v, px, py, po, re2, inv_re) schedule(static)
        for (Index i = 0; i < n; ++i) {
            const T xi = px[i], yi = py[i];
            T sum = 0;
            for (const IndexRange r : v.stencil(i)) {
#pragma omp simd reduction(+ : sum)
                for (Index j = r.begin; j < r.end; ++j) {
                    const T dx = px[j] - xi, dy = py[j] - yi;
                    const T r2 = dx * dx + dy * dy;
                    const bool in = (r2 > T(0)) & (r2 < re2);
                    const T q = T(1) - std::sqrt(in ? r2 : re2) * inv_re;
                    sum += in ? q * q * q : T(0);
                }
            }
            po[i] = sum;
        }
        benchmark::ClobberMemory();
    }
    set_rates(state, static_cast<double>(n), b.pairs());
    state.SetLabel(std::string(sizeof(T) == 4 ? "single" : "double") + " precision, " +
                   (order == Order::RowMajor ? "row-major cells" : "Morton cells"));
}

static void BM_NumberDensityOfWalls(benchmark::State& state) {
    // The simplest pass over the wall targets only: the reference of the walls' continuity
    // PND pass (BM_WallPndRateAndDiffusion visits the same targets and candidates).
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::number_density_of_kind(b.size(), b.x(), b.y(), b.kind(), kWall, b.cells.view(),
                                        b.w, b.out_a.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, static_cast<double>(std::count(b.kind(), b.kind() + b.size(), kWall)),
              b.pairs(kWall));
}

static void BM_CandidateBlocks(benchmark::State& state) {
    // Not a timing: what the culled block loop (kernels/detail/neighbor_blocks.hpp) can skip.
    // Per particle, the 8-candidate blocks of its stencil, the share of them with no lane
    // within re, and the share that the bounding-box test keeps.
    Block& b = block(state);
    const CellListView v = b.cells.view();
    kernels::detail::CulledPass bb(b.x(), b.y(), b.size());
    double blocks = 0, empty = 0, kept = 0, candidates = 0, within = 0;
    for (Index i = 0; i < b.size(); ++i) {
        const Real xi = b.x()[i], yi = b.y()[i];
        for (const IndexRange r : v.stencil(i))
            for (Index j0 = r.begin; j0 + 8 <= r.end; j0 += 8) {
                int any = 0;
                for (Index j = j0; j < j0 + 8; ++j) {
                    const Real dx = b.x()[j] - xi, dy = b.y()[j] - yi;
                    const bool in = dx * dx + dy * dy < b.w.re2;
                    any |= in;
                    within += in;
                }
                blocks += 1;
                empty += !any;
                candidates += 8;
            }
        // The blocks the culled loop itself keeps: lane 0 of each whole block it visits.
        kernels::detail::for_each_candidate_culled(v, bb, i, xi, yi, b.w.re2, [&](Index j, int l) {
            kept += (l == 0 && j % 8 == 0 && j + 8 <= b.size()) ? 1 : 0;
        });
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(blocks);
    state.counters["blocks_per_particle"] = blocks / b.size();
    state.counters["candidates_per_particle"] = candidates / b.size();
    state.counters["within_re_per_particle"] = within / b.size();
    state.counters["empty_block_share"] = empty / blocks;
    state.counters["box_kept_share"] = kept / blocks;
}

static void BM_NumberDensityMoments(benchmark::State& state) {
    // The two forms of the pass (kernels/number_density.cpp, MomentsExtra): n, grad n and M
    // only (particle shifting, corrected gradient: 6 sums); + the kernel rate of the continuity
    // PND (remedies.pnd = "continuity": 7 sums). Argument 3: the precision (0 double, 1 single).
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    static const char* names[] = {"n, grad n, M", "+ kernel rate"};
    state.SetLabel(names[state.range(2)]);
    kernels::DensityMoments mo{b.out_b.data(), b.out_c.data(), b.out_d.data(),
                               b.out_e.data(), b.out_f.data(), 1 / b.n0};
    if (state.range(2) > 0) {
        mo.u = b.store.data(RealField::U);
        mo.v = b.store.data(RealField::V);
        mo.rate = b.out_g.data();
    }
    mo.precision = state.range(3) == 1 ? kernels::Precision::Single : kernels::Precision::Double;
    for (auto _ : state) {
        kernels::number_density_moments(b.size(), b.x(), b.y(), b.kind(), b.cells.view(), b.w,
                                        b.out_a.data(), mo);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_RenormalisedGradient(benchmark::State& state) {
    // The renormalised gradient of the continuity PND (remedies.pnd_diffusion_correction =
    // "gradient"): 5 sums (the field's gradient and the moment matrix), fluid and wall layer.
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    Real* kind_real = b.kinds_real();
    std::vector<Real> f(static_cast<std::size_t>(b.size()));
    for (Index i = 0; i < b.size(); ++i)
        f[static_cast<std::size_t>(i)] = b.n0 * (1 + 1e-3 * b.y()[i]);
    for (auto _ : state) {
        kernels::renormalised_gradient(b.size(), b.x(), b.y(), kind_real, f.data(), b.cells.view(),
                                       b.w, Real(kWall), b.n0, b.out_a.data(), b.out_b.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_WallPndRateAndDiffusion(benchmark::State& state) {
    // remedies.pnd_walls: the wall layer's continuity-PND rate and diffusion sums (wall targets
    // only, about a tenth of the fixture's particles; the rates are over all particles).
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    Real* kind_real = b.kinds_real();
    std::vector<Real> nc(static_cast<std::size_t>(b.size()));
    for (Index i = 0; i < b.size(); ++i)
        nc[static_cast<std::size_t>(i)] = b.n0 * (1 - 1e-3 * b.y()[i]);
    for (auto _ : state) {
        kernels::wall_pnd_rate_and_diffusion(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                                             b.store.data(RealField::V), kind_real, nc.data(),
                                             b.cells.view(), b.w, 1e-3 * b.n0, nullptr, nullptr,
                                             b.out_a.data(), b.out_b.data());
        benchmark::ClobberMemory();
    }
    // Rates of the wall targets it computes (the pass skips every other particle).
    set_rates(state, static_cast<double>(std::count(b.kind(), b.kind() + b.size(), kWall)),
              b.pairs(kWall));
}

static void BM_PressureGradient(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    const auto form = static_cast<kernels::GradientForm>(state.range(2));
    kernels::neighbour_min(b.size(), b.x(), b.y(), b.store.data(RealField::P), b.cells.view(),
                           b.w.re, b.out_c.data());
    std::fill(b.out_d.begin(), b.out_d.end(), b.n0);
    kernels::GradientExtras ex;
    if (!kernels::needs_separate_pmin(form)) ex.p_min_out = b.out_e.data();
    std::vector<Real> p_over_n(static_cast<std::size_t>(b.size()));
    ex.p_over_n = p_over_n.data();  // pnd: filled by the pass (its per-particle division)
    for (auto _ : state) {
        kernels::pressure_gradient(form, b.size(), b.x(), b.y(), b.store.data(RealField::P),
                                   b.out_c.data(), b.out_d.data(), b.kind(), b.cells.view(), b.w,
                                   b.grad_coef(), b.out_a.data(), b.out_b.data(), ex);
        benchmark::ClobberMemory();
    }
    static const char* names[] = {"plain", "min", "symmetric", "cmps", "cmps_i", "pnd"};
    state.SetLabel(names[state.range(2)]);
    set_rates(state, b.size(), b.pairs());
}

static void BM_PressureGradientWithCollisionFlags(benchmark::State& state) {
    // The pass of the plain step (cmps_i with the collision flags); argument 2: the precision
    // (0 double, 1 single: solver.precision).
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    std::vector<std::int32_t> flags(static_cast<std::size_t>(b.size()));
    kernels::GradientExtras ex;
    ex.p_min_out = b.out_c.data();
    ex.near_flag = flags.data();
    ex.near = 0.81 * b.l0;
    ex.precision = state.range(2) == 1 ? kernels::Precision::Single : kernels::Precision::Double;
    for (auto _ : state) {
        kernels::pressure_gradient(kernels::GradientForm::CmpsI, b.size(), b.x(), b.y(),
                                   b.store.data(RealField::P), b.out_c.data(), b.out_d.data(),
                                   b.kind(), b.cells.view(), b.w, b.grad_coef(), b.out_a.data(),
                                   b.out_b.data(), ex);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_NeighbourMin(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::neighbour_min(b.size(), b.x(), b.y(), b.store.data(RealField::P), b.cells.view(),
                               b.w.re, b.out_a.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_ViscousLaplacian(benchmark::State& state) {
    // lap u and grad u (the pass of every step without SPS)
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::VelocityDerivatives out{b.out_a.data(), b.out_b.data(), b.out_c.data(),
                                         b.out_d.data(), b.out_e.data()};
        kernels::velocity_derivatives(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                                      b.store.data(RealField::V), b.kind(), b.cells.view(), b.w,
                                      b.lap_coef(), b.grad_coef(), out);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_ViscousLaplacianWithSpsGradient(benchmark::State& state) {
    // the same pass with grad nu_t (SPS on, the default); argument 2: the precision (0 double,
    // 1 single: solver.precision)
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    Real* kind_real = b.kinds_real();
    for (auto _ : state) {
        kernels::VelocityDerivatives out{b.out_a.data(), b.out_b.data(), b.out_c.data(),
                                         b.out_d.data(), b.out_e.data()};
        out.nut = b.store.data(RealField::NuT);
        out.kind_real = kind_real;
        out.gx_nut = b.out_g.data();
        out.gy_nut = b.out_h.data();
        out.precision =
            state.range(2) == 1 ? kernels::Precision::Single : kernels::Precision::Double;
        kernels::velocity_derivatives(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                                      b.store.data(RealField::V), b.kind(), b.cells.view(), b.w,
                                      b.lap_coef(), b.grad_coef(), out);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_Divergence(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::divergence(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                            b.store.data(RealField::V), b.kind(), b.cells.view(), b.w,
                            b.grad_coef(), b.out_a.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_SpsEddyViscosityAndAcceleration(benchmark::State& state) {
    // pointwise: nu_t from the strain rate, then 2 S.grad nu_t
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::sps_eddy_viscosity(b.size(), b.kind(), b.out_c.data(), b.out_d.data(),
                                    b.out_e.data(), 0.15, b.l0, b.out_f.data());
        kernels::sps_acceleration(b.size(), b.kind(), b.out_c.data(), b.out_d.data(),
                                  b.out_e.data(), b.out_g.data(), b.out_h.data(), b.out_a.data(),
                                  b.out_b.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), 0);
}

static void BM_EquationOfState(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    kernels::number_density(b.size(), b.x(), b.y(), b.cells.view(), b.w, b.out_a.data());
    kernels::EosParams e;
    e.c0 = 35;
    e.n0 = b.n0;
    std::vector<std::int32_t> surf(static_cast<std::size_t>(b.size()));
    for (auto _ : state) {
        kernels::equation_of_state(b.size(), b.out_a.data(), b.kind(), e, b.out_b.data(),
                                   surf.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), 0);
}

static void BM_PressureSmoothing(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    std::vector<std::int32_t> surf(static_cast<std::size_t>(b.size()), 0);
    Real* kind_real = b.kinds_real();
    for (auto _ : state) {
        kernels::pressure_smoothing(b.size(), b.x(), b.y(), b.store.data(RealField::P), kind_real,
                                    surf.data(), b.cells.view(), b.w, 0.5, 9810, b.out_a.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_Collision(benchmark::State& state) {
    // all particles (a step visits only the few flagged by the gradient pass)
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    Real* kind_real = b.kinds_real();
    for (auto _ : state) {
        kernels::collision(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                           b.store.data(RealField::V), kind_real, b.store.data(RealField::WallNx),
                           b.store.data(RealField::WallNy), b.cells.view(), 0.5 * b.l0, 0.2,
                           b.out_a.data(), b.out_b.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

#define WCMPS_KERNEL_BENCH(fn)                                  \
    BENCHMARK(fn)                                               \
        ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}}) \
        ->UseRealTime()                                         \
        ->Unit(benchmark::kMicrosecond)
WCMPS_KERNEL_BENCH(BM_NumberDensity);
WCMPS_KERNEL_BENCH(BM_NumberDensitySingle);
BENCHMARK_TEMPLATE(BM_SimplestPass, double)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_SimplestPass, float)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NumberDensityMoments)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {0, 1}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
WCMPS_KERNEL_BENCH(BM_RenormalisedGradient);
WCMPS_KERNEL_BENCH(BM_NumberDensityOfWalls);
BENCHMARK(BM_CandidateBlocks)->Arg(100000)->Iterations(1);
WCMPS_KERNEL_BENCH(BM_WallPndRateAndDiffusion);
BENCHMARK(BM_PressureGradient)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {0, 1, 2, 3, 4, 5}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureGradientWithCollisionFlags)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
WCMPS_KERNEL_BENCH(BM_NeighbourMin);
WCMPS_KERNEL_BENCH(BM_ViscousLaplacian);
BENCHMARK(BM_ViscousLaplacianWithSpsGradient)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
WCMPS_KERNEL_BENCH(BM_Divergence);
WCMPS_KERNEL_BENCH(BM_SpsEddyViscosityAndAcceleration);
WCMPS_KERNEL_BENCH(BM_EquationOfState);
WCMPS_KERNEL_BENCH(BM_PressureSmoothing);
WCMPS_KERNEL_BENCH(BM_Collision);

}  // namespace wcmps::bench
