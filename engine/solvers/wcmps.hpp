// SPDX-License-Identifier: MIT
/// \file
/// \brief Weakly compressible MPS (Shakibaeinia & Jin 2010; method.md §1.6) with the
/// pressure-oscillation remedies of method.md §4 (keys remedies.*): the pressure comes from the
/// number density by the equation of state, no linear system.
#pragma once

#include "engine/solvers/solver.hpp"
#include "kernels/pressure.hpp"
#include "kernels/weight.hpp"

namespace wcmps {

class Wcmps final : public Solver {
  public:
    /// The (1 - r/re)^3 weight with re = mps.re l0 and its lattice constants (method.md §1.1).
    Wcmps(const CaseConfig& cfg, Derived& d);

    Real reach() const override { return w_.re; }
    bool weakly_compressible() const override { return true; }
    void start(StepState& s) override;
    Real step(StepState& s, Real dt) override;

  private:
    /// n* at r* by summation, with the moments the remedies need (grad n, M), the kernel rate
    /// of the continuity PND and the walls' rate and diffusion (method.md §1.6 step 3, §4.2).
    void number_density(StepState& s);
    /// n^{n+1} of the continuity PND into NCs (method.md §4.2).
    void continuity_pnd(StepState& s, Real dt);
    /// The equation of state with the free-surface rule and clipping (§1.6 step 4), then the
    /// bulk-viscous pressure, the pressure smoothing, the fluid-read wall pressure (§4) and the
    /// dummies' pressure, at the positions (xs, ys).
    void pressure(StepState& s, const Real* xs, const Real* ys);
    /// Dynamic pair-wise collision (Jandaghian et al. 2021, method.md §4.4) or the
    /// fixed-restitution collision (§1.6 step 6), at r^{n+1}.
    void collision(StepState& s, Real dt, Real disp2b, Real shift2);
    /// Fickian shifting (method.md §4.3) with grad n from the density pass at r*.
    void shift(StepState& s, Real dt);
    /// The continuity PND starts at the hydrostatic density of each water block.
    void start_continuity_pnd(StepState& s);

    kernels::CubicWeight w_;
    kernels::EosParams eos_;
};

}  // namespace wcmps
