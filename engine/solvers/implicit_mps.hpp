// SPDX-License-Identifier: MIT
/// \file
/// \brief Implicit (standard) MPS (Koshizuka & Oka 1996; method.md §3.1): the WC-MPS predictor
/// and corrector around a pressure Poisson equation in place of the equation of state, solved
/// by conjugate gradients (kernels/linear/ppe_cg.hpp). Keys implicit_mps.*.
#pragma once

#include "engine/solvers/solver.hpp"
#include "kernels/ppe.hpp"
#include "kernels/weight.hpp"

#include <Eigen/Core>

namespace wcmps {

class ImplicitMps final : public Solver {
  public:
    /// The (1 - r/re)^3 weight with re = implicit_mps.re_density l0 for the number density, the
    /// gradient and the sources, and implicit_mps.re_laplacian l0 for the Laplacian (Poisson
    /// equation and viscosity), with their lattice constants (method.md §3.1).
    ImplicitMps(const CaseConfig& cfg, Derived& d);

    Real reach() const override { return wl_.re; }
    void start(StepState& s) override;
    Real step(StepState& s, Real dt) override;

  private:
    /// n* at r* for every particle (dummies complete the wall support) and the free-surface
    /// flags n* < beta n0 (method.md §3.1 step 2).
    void number_density(StepState& s);
    /// Assemble and solve (-A) p = -b (method.md §3.2) from the warm start of the last step.
    void solve_pressure(StepState& s, Real dt);
    /// The solution into p, negative pressure clipped (mps.clip_negative), and the dummies'.
    void scatter_pressure(StepState& s);

    kernels::CubicWeight wd_;  ///< number density, gradient, sources
    kernels::CubicWeight wl_;  ///< Laplacian
    kernels::ppe::Params ppe_;
    // The assembled system is reused so that its buffers are reallocated only when it grows;
    // the solution is the warm start of the next solve.
    kernels::ppe::System system_;
    Eigen::VectorXd solution_;
};

}  // namespace wcmps
