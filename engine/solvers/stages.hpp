// SPDX-License-Identifier: MIT
/// \file
/// \brief The stages the methods share (method.md §1.6, §3.1, §5): the sort at r^n, the
/// predictor's velocity derivatives, SPS and update, the pressure gradient with the corrector,
/// the collision, the dummies' pressure and the hydrostatic initial pressure. Each stage is a
/// named call whose body hands the state's fields to kernels; solvers compose them.
#pragma once

#include "engine/step_state.hpp"

namespace wcmps::stages {

/// Sort every persistent field along the Morton curve at r^n and build the cell list.
void sort(StepState& s);
/// One neighbour pass at r^n: lap u, grad u (for SPS and div u) and, with SPS, grad nu_t of the
/// previous step; with the continuity PND also its delta-MPS diffusion sum, with the acoustic
/// viscosity its pair sum (method.md §1.5, §2, §4.1-4.2).
template <class Weight>
void velocity_derivatives(StepState& s, const Weight& w);
/// SPS eddy viscosity nu_t = (Cs l0)^2 |S| and the acceleration 2 S.grad nu_t (method.md §2);
/// zero without SPS. Sets s.nut_max.
void sps(StepState& s);
/// u*, r* from u^n, r^n (kernels::predict, method.md §1.6 step 2). Returns the largest squared
/// displacement of a fluid particle [m^2].
Real predictor(StepState& s, Real dt, Real theta);
/// sort, velocity_derivatives, sps, predictor: the predictor step of every method.
template <class Weight>
Real predict(StepState& s, Real dt, const Weight& w, Real theta);

/// grad p at r* (method.md §1.4, the form of mps.gradient; with remedies.corrected_gradient the
/// corrective matrix, §3.3) into (AxP, AyP), and the flags of the particles that may collide.
template <class Weight>
void pressure_gradient(StepState& s, const Weight& w);
/// u^{n+1} = u* - theta dt grad p / rho0, r^{n+1} = r^n + dt u^{n+1}. Returns the largest
/// |r^{n+1} - r^n|^2 [m^2]; shift2 the largest |r^{n+1} - r*|^2.
Real correct(StepState& s, Real dt, Real theta, Real& shift2);
/// Collision (method.md §1.6 step 6) at r^{n+1} on the particles the gradient pass flagged
/// (all of them if they moved too far since r*).
void collide(StepState& s, Real dt, Real disp2b, Real shift2);
/// Dummies take the pressure of their wall-layer parent plus rho0 g (y_w - y) (method.md §1.7).
void dummy_pressure_from_walls(StepState& s, const Real* ys);
/// p = rho0 g (y_top - y) in each water block, 0 on the walls: the implicit solvers' warm start
/// at t = 0.
void hydrostatic_guess(StepState& s);

}  // namespace wcmps::stages
