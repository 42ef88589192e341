// SPDX-License-Identifier: MIT
/// \file
/// \brief The implicit-MPS time step (Koshizuka & Oka 1996; method.md §3.1): the WC-MPS
/// predictor and corrector around a pressure Poisson equation in place of the equation of
/// state, on the same particles, walls, cell list and probes.
#include "engine/simulation.hpp"
#include "engine/step_internal.hpp"
#include "kernels/number_density.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace wcmps {

void Simulation::step_mps(Real dt) {
    step_mps_with(dt, wdc_, wlc_);
}

template <class Weight>
void Simulation::step_mps_with(Real dt, const Weight& wd, const Weight& wl) {
    // ---- Step 1: predictor with gravity, viscosity and SPS; no pressure (theta = 1) ----
    // The Laplacian of the viscous term uses the Laplacian weight (method.md §3.1).
    const Real disp2 = predict(dt, wl, Real(1));
    poll("the predictor");
    {
        ScopedTimer tm(times_.sort);
        resort_if_moved(disp2, RealField::Xs, RealField::Ys);
    }
    const Index n = store_.size();
    const Real* xs = store_.data(RealField::Xs);
    const Real* ys = store_.data(RealField::Ys);
    const Real* us = store_.data(RealField::Us);
    const Real* vs = store_.data(RealField::Vs);
    const std::int32_t* kind = store_.data(IntField::Kind);
    std::int32_t* surf = store_.data(IntField::Surface);
    Real* nd = store_.data(RealField::N);
    Real* p = store_.data(RealField::P);
    const CellListView cl = cells_.view();

    // ---- Step 2: n* at r* (all particles: dummies complete the wall support) ----
    {
        ScopedTimer tm(times_.density);
        kernels::number_density(n, xs, ys, cl, wd, nd);
    }
    // Free surface (method.md §3.1 step 2): fluid or wall-layer particles with n* < beta n0
    // take the Dirichlet condition p = 0; a wall particle with no water over it is one.
    const Real n_surf = cfg_.mps.beta * d_.n0;
#pragma omp parallel for default(none) firstprivate(n, kind, nd, surf, n_surf) schedule(static)
    for (Index i = 0; i < n; ++i)
        surf[i] = (kind[i] != kDummy && nd[i] < n_surf) ? 1 : 0;

    // ---- Step 3: assemble and solve (-A) p = -b (method.md §3.2) ----
    Implicit& im = *implicit_;
    kernels::ppe::Params& prm = im.ppe;
    prm.dt = dt;
    {
        ScopedTimer tm(times_.ppe_assembly);
        kernels::ppe::assemble(n, xs, ys, us, vs, nd, kind, surf, cl, wl, wd, prm, im.system);
        kernels::ppe::gather_guess(im.system, p, im.solution);  // warm start: p of the last step
    }
    poll("the Poisson assembly");
    PpeSolveOptions opt;
    opt.incomplete_cholesky = cfg_.implicit_mps.incomplete_cholesky;
    const PpeSolveStats st =
        solve_ppe(im.system.matrix, im.system.rhs, im.solution, cfg_.implicit_mps.tolerance,
                  cfg_.implicit_mps.max_iterations, opt);
    times_.ppe_setup += st.setup_seconds;
    times_.ppe_solve += st.solve_seconds;
    ++solver_.solves;
    solver_.iterations += st.total_iterations;
    solver_.max_iterations = std::max(solver_.max_iterations, st.total_iterations);
    solver_.last_residual = st.residual;
    solver_.max_residual = std::max(solver_.max_residual, st.residual);
    solver_.fallbacks += st.attempts > 1 ? 1 : 0;
    solver_.rows = im.system.rows();
    poll("the Poisson solve");
    if (!st.converged) {
        std::ostringstream os;
        os << "pressure Poisson solve did not reach implicit_mps.tolerance = "
           << cfg_.implicit_mps.tolerance
           << " within implicit_mps.max_iterations = " << cfg_.implicit_mps.max_iterations
           << " (relative residual " << st.residual << " after " << st.total_iterations
           << " iterations, " << st.attempts << " solver(s), " << im.system.rows() << " unknowns)";
        raise_failure("solver", -1, os.str(),
                      "raise implicit_mps.max_iterations or loosen implicit_mps.tolerance");
    }
    {
        ScopedTimer tm(times_.eos);
        // method.md §3.1 step 5: negative pressure clipped after the solve (mps.clip_negative).
        kernels::ppe::scatter_solution(im.system, im.solution, n, kind, cfg_.mps.clip_negative, p);
        dummy_pressure_from_walls(ys);
    }

    // ---- Step 4: corrector u^{n+1} = u* - dt grad p^{n+1} / rho0 (gradient with re 2.1 l0) ----
    Real disp2b = 0, shift2 = 0;
    gradient_and_corrector(dt, wd, Real(1), disp2b, shift2);
    if (cfg_.mps.collision) collide(dt, disp2b, shift2);
}

}  // namespace wcmps
