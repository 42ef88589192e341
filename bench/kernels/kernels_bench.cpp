// SPDX-License-Identifier: MIT
// Neighbour kernels at 1e4, 1e5, 1e6 particles, 1 and 2 threads.
#include "bench/support/fixtures.hpp"
#include "kernels/collision.hpp"
#include "kernels/number_density.hpp"
#include "kernels/pressure.hpp"
#include "kernels/viscous.hpp"

#include <benchmark/benchmark.h>

#include <memory>

namespace wcmps::bench {

namespace {
Block& block(benchmark::State& state) {
    static std::unique_ptr<Block> b;
    static Index last = -1;
    if (last != static_cast<Index>(state.range(0))) {
        b = std::make_unique<Block>(static_cast<Index>(state.range(0)), Order::Morton);
        last = static_cast<Index>(state.range(0));
    }
    return *b;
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

static void BM_PressureGradientCmpsI(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::pressure_gradient(kernels::GradientForm::CmpsI, b.size(), b.x(), b.y(),
                                   b.store.data(RealField::P), b.out_c.data(), b.out_d.data(),
                                   b.kind(), b.cells.view(), b.w, b.grad_coef(), b.out_a.data(),
                                   b.out_b.data(), {b.out_c.data()});
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_PressureGradientCmpsIWithCollisionFlags(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    std::vector<std::int32_t> flags(static_cast<std::size_t>(b.size()));
    kernels::GradientExtras ex;
    ex.p_min_out = b.out_c.data();
    ex.near_flag = flags.data();
    ex.near = 0.81 * b.l0;
    for (auto _ : state) {
        kernels::pressure_gradient(kernels::GradientForm::CmpsI, b.size(), b.x(), b.y(),
                                   b.store.data(RealField::P), b.out_c.data(), b.out_d.data(),
                                   b.kind(), b.cells.view(), b.w, b.grad_coef(), b.out_a.data(),
                                   b.out_b.data(), ex);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_ViscousLaplacian(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::VelocityDerivatives out{b.out_a.data(), b.out_b.data(), b.out_c.data(),
                                         b.out_d.data(), b.out_e.data()};
        out.nut = b.store.data(RealField::NuT);
        out.gx_nut = b.out_g.data();
        out.gy_nut = b.out_h.data();
        kernels::velocity_derivatives(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                                      b.store.data(RealField::V), b.kind(), b.cells.view(), b.w,
                                      b.lap_coef(), b.grad_coef(), out);
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

static void BM_Collision(benchmark::State& state) {
    Block& b = block(state);
    Threads t(static_cast<int>(state.range(1)));
    for (auto _ : state) {
        kernels::collision(b.size(), b.x(), b.y(), b.store.data(RealField::U),
                           b.store.data(RealField::V), b.kind(), b.store.data(RealField::WallNx),
                           b.store.data(RealField::WallNy), b.cells.view(), 0.5 * b.l0, 0.2,
                           b.out_a.data(), b.out_b.data());
        benchmark::ClobberMemory();
    }
    set_rates(state, b.size(), b.pairs());
}

#define WCMPS_KERNEL_BENCH(fn)                            \
    BENCHMARK(fn)                                         \
        ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}}) \
        ->UseRealTime()                                   \
        ->Unit(benchmark::kMicrosecond)
WCMPS_KERNEL_BENCH(BM_NumberDensity);
WCMPS_KERNEL_BENCH(BM_PressureGradientCmpsI);
WCMPS_KERNEL_BENCH(BM_PressureGradientCmpsIWithCollisionFlags);
WCMPS_KERNEL_BENCH(BM_ViscousLaplacian);
WCMPS_KERNEL_BENCH(BM_Collision);

}  // namespace wcmps::bench
