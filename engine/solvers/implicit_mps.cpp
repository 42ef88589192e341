// SPDX-License-Identifier: MIT
#include "engine/solvers/implicit_mps.hpp"

#include "engine/solvers/stages.hpp"
#include "kernels/integrate.hpp"
#include "kernels/lattice.hpp"
#include "kernels/linear/ppe_cg.hpp"
#include "kernels/number_density.hpp"

#include <algorithm>
#include <sstream>

namespace wcmps {

ImplicitMps::ImplicitMps(const CaseConfig& cfg, Derived& d)
    : wd_(cfg.implicit_mps.re_density * cfg.spacing),
      wl_(cfg.implicit_mps.re_laplacian * cfg.spacing) {
    set_lattice_constants(d, wd_.re, kernels::square_lattice_constants(wd_, d.l0),
                          kernels::square_lattice_constants(wl_, d.l0));
    namespace ppe = kernels::ppe;
    ppe_.laplacian = cfg.implicit_mps.laplacian == PpeLaplacian::Hl ? ppe::Laplacian::HL
                                                                    : ppe::Laplacian::Standard;
    ppe_.source = cfg.implicit_mps.source == PpeSource::Mixed   ? ppe::Source::Mixed
                  : cfg.implicit_mps.source == PpeSource::Hs    ? ppe::Source::HS
                  : cfg.implicit_mps.source == PpeSource::HsEcs ? ppe::Source::HS_ECS
                                                                : ppe::Source::Pnd;
    ppe_.rho0 = cfg.rho0;
    ppe_.n0 = d.n0;
    ppe_.n0_lap = d.n0_lap;
    ppe_.lambda_lap = d.lambda;
    ppe_.gamma_r = cfg.implicit_mps.gamma_r;
    ppe_.alpha = cfg.implicit_mps.compressibility;
    ppe_.dummy_gravity = cfg.g;
}

void ImplicitMps::start(StepState& s) {
    // p = 0 at rest on the uncompressed lattice: the first solve builds the pressure.
    kernels::number_density(s.store.size(), s.store.data(RealField::X), s.store.data(RealField::Y),
                            s.cells.view(), wd_, s.store.data(RealField::N));
    stages::hydrostatic_guess(s);
}

Real ImplicitMps::step(StepState& s, Real dt) {
    // Predictor with gravity, viscosity and SPS; no pressure (theta = 1). The Laplacian of the
    // viscous term uses the Laplacian weight (method.md §3.1).
    const Real disp2 = stages::predict(s, dt, wl_, Real(1));
    s.poll("the predictor");
    {
        ScopedTimer tm(s.times.sort);
        s.resort_if_moved(disp2, RealField::Xs, RealField::Ys);
    }
    number_density(s);
    solve_pressure(s, dt);
    scatter_pressure(s);
    // Corrector u^{n+1} = u* - dt grad p^{n+1} / rho0 (the gradient with the density weight).
    stages::pressure_gradient(s, wd_);
    Real shift2 = 0;
    const Real disp2b = stages::correct(s, dt, Real(1), shift2);
    if (s.cfg.mps.collision) stages::collide(s, dt, disp2b, shift2);
    return dt;
}

void ImplicitMps::number_density(StepState& s) {
    ParticleStore& st = s.store;
    const Index n = st.size();
    Real* nd = st.data(RealField::N);
    {
        ScopedTimer tm(s.times.density);
        kernels::number_density(n, st.data(RealField::Xs), st.data(RealField::Ys), s.cells.view(),
                                wd_, nd);
    }
    // A wall particle with no water over it is a free-surface particle too (p = 0).
    kernels::free_surface_flags(n, st.data(IntField::Kind), nd, s.cfg.mps.beta * s.d.n0,
                                st.data(IntField::Surface));
}

void ImplicitMps::solve_pressure(StepState& s, Real dt) {
    ParticleStore& st = s.store;
    const ImplicitMpsConfig& c = s.cfg.implicit_mps;
    ppe_.dt = dt;
    {
        ScopedTimer tm(s.times.ppe_assembly);
        kernels::ppe::assemble(st.size(), st.data(RealField::Xs), st.data(RealField::Ys),
                               st.data(RealField::Us), st.data(RealField::Vs),
                               st.data(RealField::N), st.data(IntField::Kind),
                               st.data(IntField::Surface), s.cells.view(), wl_, wd_, ppe_, system_);
        // Warm start: p of the last step.
        kernels::ppe::gather_guess(system_, st.data(RealField::P), solution_);
    }
    s.poll("the Poisson assembly");
    kernels::linear::PpeSolveOptions opt;
    opt.incomplete_cholesky = c.incomplete_cholesky;
    const kernels::linear::PpeSolveStats r = kernels::linear::solve_ppe(
        system_.matrix, system_.rhs, solution_, c.tolerance, c.max_iterations, opt);
    s.times.ppe_setup += r.setup_seconds;
    s.times.ppe_solve += r.solve_seconds;
    SolverStats& stats = s.solver;
    ++stats.solves;
    stats.iterations += r.total_iterations;
    stats.max_iterations = std::max(stats.max_iterations, r.total_iterations);
    stats.last_residual = r.residual;
    stats.max_residual = std::max(stats.max_residual, r.residual);
    stats.fallbacks += r.attempts > 1 ? 1 : 0;
    stats.rows = system_.rows();
    s.poll("the Poisson solve");
    if (r.converged) return;
    std::ostringstream os;
    os << "pressure Poisson solve did not reach implicit_mps.tolerance = " << c.tolerance
       << " within implicit_mps.max_iterations = " << c.max_iterations << " (relative residual "
       << r.residual << " after " << r.total_iterations << " iterations, " << r.attempts
       << " solver(s), " << system_.rows() << " unknowns)";
    s.raise_failure("solver", -1, os.str(),
                    "raise implicit_mps.max_iterations or loosen implicit_mps.tolerance");
}

void ImplicitMps::scatter_pressure(StepState& s) {
    ScopedTimer tm(s.times.eos);
    ParticleStore& st = s.store;
    const Index n = st.size();
    // method.md §3.1 step 5: negative pressure clipped after the solve (mps.clip_negative).
    kernels::ppe::scatter_solution(system_, solution_, n, st.data(IntField::Kind),
                                   s.cfg.mps.clip_negative, st.data(RealField::P));
    stages::dummy_pressure_from_walls(s, st.data(RealField::Ys));
}

}  // namespace wcmps
