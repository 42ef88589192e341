// SPDX-License-Identifier: MIT
// The kernels of the comparator methods (issue 6) on the benchmark block: the assembly of the
// pressure Poisson equation of implicit MPS (kernels/ppe.hpp) and its CG solve
// (kernels/linear/ppe_cg.hpp), and one relaxed Jacobi sweep of IISPH
// (kernels/linear/iisph_jacobi.hpp).
#include "bench/support/fixtures.hpp"
#include "kernels/iisph.hpp"
#include "kernels/kinds.hpp"
#include "kernels/linear/iisph_jacobi.hpp"
#include "kernels/linear/ppe_cg.hpp"
#include "kernels/number_density.hpp"
#include "kernels/ppe.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace wcmps::bench {

namespace {
/// The block with the number density and free-surface flags of implicit MPS (the cubic weight
/// of the fixture, re = 4 l0 for both the density and the Laplacian).
struct PpeBlock {
    Block b;
    std::vector<Real> nd;
    std::vector<std::int32_t> surface;
    kernels::ppe::Params prm;
    explicit PpeBlock(Index n) : b(n, Order::Morton) {
        nd.resize(static_cast<std::size_t>(b.size()));
        surface.resize(nd.size());
        kernels::number_density(b.size(), b.x(), b.y(), b.cells.view(), b.w, nd.data());
        for (std::size_t i = 0; i < nd.size(); ++i)
            surface[i] = (b.kind()[i] != kDummy && nd[i] < 0.97 * b.n0) ? 1 : 0;
        prm.rho0 = 1000;
        prm.dt = 1e-3;
        prm.n0 = prm.n0_lap = b.n0;
        prm.lambda_lap = b.lambda;
        prm.dummy_gravity = 9.81;
    }
};
}  // namespace

static void BM_PpeAssembly(benchmark::State& state) {
    PpeBlock p(static_cast<Index>(state.range(0)));
    Threads t(static_cast<int>(state.range(1)));
    kernels::ppe::System sys;
    for (auto _ : state) {
        kernels::ppe::assemble(p.b.size(), p.b.x(), p.b.y(), nullptr, nullptr, p.nd.data(),
                               p.b.kind(), p.surface.data(), p.b.cells.view(), p.b.w, p.b.w, p.prm,
                               sys);
        benchmark::DoNotOptimize(sys.matrix.nonZeros());
    }
    state.counters["rows"] = static_cast<double>(sys.rows());
    set_rates(state, static_cast<double>(p.b.size()), p.b.pairs());
}

static void BM_PpeSolve(benchmark::State& state) {
    // From a zero guess to 1e-9: an upper bound of one step's solve (the engine warm-starts).
    PpeBlock p(static_cast<Index>(state.range(0)));
    Threads t(static_cast<int>(state.range(1)));
    kernels::ppe::System sys;
    kernels::ppe::assemble(p.b.size(), p.b.x(), p.b.y(), nullptr, nullptr, p.nd.data(), p.b.kind(),
                           p.surface.data(), p.b.cells.view(), p.b.w, p.b.w, p.prm, sys);
    kernels::linear::PpeSolveOptions opt;
    opt.incomplete_cholesky = state.range(2) == 1;
    kernels::linear::PpeSolveStats st;
    for (auto _ : state) {
        Eigen::VectorXd x;
        st = kernels::linear::solve_ppe(sys.matrix, sys.rhs, x, 1e-9, 100000, opt);
        benchmark::DoNotOptimize(x.data());
    }
    state.counters["iterations"] = st.iterations;
    state.counters["setup_s"] = st.setup_seconds;
    state.counters["rows"] = static_cast<double>(sys.rows());
    state.SetLabel(opt.incomplete_cholesky ? "ICCG" : "CG+Jacobi");
    set_rates(state, static_cast<double>(p.b.size()), 0);
}

static void BM_IisphJacobiSweep(benchmark::State& state) {
    // Cells of the support 2h = 2 l0 plus the skin 0.1 l0, as the engine builds them for IISPH
    // (Simulation: re = 2h, cell = re + 0.1 l0); cells of 4.2 l0 would give each particle 4x
    // the candidates it has in a run.
    Block b(static_cast<Index>(state.range(0)), Order::Morton, 2.1);
    Threads t(static_cast<int>(state.range(1)));
    const kernels::iisph::CubicSpline2D w(b.l0);
    kernels::iisph::Params prm;
    prm.mass = kernels::iisph::calibrated_mass(b.l0, b.l0, 1000);
    prm.dt = 1e-3;
    prm.cell_size = 2.1 * b.l0;
    prm.boundary_force_factor = 2;
    const auto n = static_cast<std::size_t>(b.size());
    std::vector<Real> vb(n), rho(n), dx(n), dy(n), radv(n), aii(n), sx(n), sy(n), err(n), p(n),
        q(n);
    const CellListView cl = b.cells.view();
    const Real* u = b.store.data(RealField::U);
    const Real* v = b.store.data(RealField::V);
    for (std::size_t i = 0; i < n; ++i)
        vb[i] = b.kind()[i] == kFluid ? 0 : prm.mass / 1000;
    Real* kr = b.store.data(RealField::KindR);  // as the engine fills it at every sort
    kernels::kinds_as_real(b.size(), b.kind(), kr);
    kernels::iisph::density(b.size(), b.x(), b.y(), kr, vb.data(), cl, w, prm, rho.data());
    kernels::iisph::advection_terms(b.size(), b.x(), b.y(), u, v, kr, vb.data(), rho.data(), cl, w,
                                    prm, dx.data(), dy.data(), radv.data());
    kernels::iisph::a_ii(b.size(), b.x(), b.y(), kr, vb.data(), rho.data(), dx.data(), dy.data(),
                         cl, w, prm, aii.data());
    std::copy(b.store.data(RealField::P), b.store.data(RealField::P) + n, p.begin());
    const kernels::iisph::JacobiScratch scratch{sx.data(), sy.data(), err.data()};
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            kernels::iisph::jacobi_iteration({b.size(), b.x(), b.y(), kr, vb.data(), rho.data()},
                                             {dx.data(), dy.data(), radv.data(), aii.data()},
                                             p.data(), cl, w, prm, scratch, q.data()));
    }
    // Pairs within the support 2h = 2 l0 (not the fixture's re = 4 l0): two passes per sweep.
    double pairs = 0;
    for (Index i = 0; i < b.size(); ++i)
        for (const IndexRange r : cl.stencil(i))
            for (Index j = r.begin; j < r.end; ++j) {
                const Real ddx = b.x()[j] - b.x()[i], ddy = b.y()[j] - b.y()[i];
                const Real r2 = ddx * ddx + ddy * ddy;
                pairs += (r2 > 0 && r2 < w.support2) ? 1 : 0;
            }
    set_rates(state, static_cast<double>(b.size()), 2 * pairs);
}

BENCHMARK(BM_PpeAssembly)
    ->ArgsProduct({{10000, 100000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PpeSolve)
    ->ArgsProduct({{10000, 100000}, {1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IisphJacobiSweep)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace wcmps::bench
