// SPDX-License-Identifier: MIT
/// \file
/// \brief Implicit incompressible SPH (Ihmsen et al. 2014; method.md §5) on the particles, walls
/// and cell list of the MPS methods: the wall and dummy layers are Akinci boundary particles,
/// the pressure comes from a relaxed Jacobi iteration (kernels/iisph.hpp). Keys iisph.*.
#pragma once

#include "engine/solvers/solver.hpp"
#include "kernels/iisph.hpp"
#include "kernels/linear/iisph_jacobi.hpp"
#include "kernels/weight.hpp"

#include <vector>

namespace wcmps {

class Iisph final : public Solver {
  public:
    /// The cubic spline of smoothing length h = iisph.h l0 (support 2h), and the MPS lattice
    /// constants of the (1 - r/re)^3 weight with re = 2h for the shared viscous Laplacian.
    Iisph(const CaseConfig& cfg, Derived& d);

    Real reach() const override { return w_.re; }
    void start(StepState& s) override;
    /// A step whose pressure iteration stalls at the cap is redone from the same state with
    /// half the time step (the density error of the prediction falls as dt^2), up to
    /// iisph.retries times; the next steps grow back to the CFL step (StepState::dt_scale).
    Real step(StepState& s, Real dt) override;

  private:
    /// One attempt; false if the iteration stalled and the step is to be redone.
    bool attempt(StepState& s, Real dt, int attempt);
    /// The warm start of a retry is that of the first attempt (the solve overwrites p).
    void keep_or_restore_warm_start(StepState& s, int attempt);
    /// V_b (every step: the gate moves), rho, the non-pressure terms that need rho, d_ii,
    /// rho_adv and a_ii (method.md §5 steps 1, 2, 4, 5, 7).
    void set_up(StepState& s, Real dt);
    /// Relaxed Jacobi from the warm start (steps 6, 8); false if it stalled.
    bool solve(StepState& s, Real dt, int attempt);
    /// Pressure acceleration (step 9), boundary pressures and symplectic Euler (step 10).
    void advance(StepState& s, Real dt);
    /// Boundary volumes: m / rho0 of a lattice particle (iisph.boundary_volume = "lattice") or
    /// Akinci's 1 / sum_b W_bk.
    void boundary_volumes(StepState& s, Real* vb) const;
    /// N = n0 rho / rho0 and the surface flags, the fields every method shares.
    void density_fields(StepState& s) const;

    kernels::CubicWeight w_;  ///< the MPS weight of the shared viscous Laplacian (re = 2h)
    kernels::iisph::CubicSpline2D spline_;
    kernels::iisph::Params prm_;
    kernels::iisph::SolveControl control_;
    std::vector<std::int32_t> retry_id_;  ///< particle order of the first attempt
    std::vector<Real> retry_p_;           ///< its warm-start pressure [Pa]
};

}  // namespace wcmps
