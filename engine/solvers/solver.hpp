// SPDX-License-Identifier: MIT
/// \file
/// \brief The interface of a pressure solver (key solver.method): WC-MPS (wcmps.hpp), implicit
/// MPS (implicit_mps.hpp) and IISPH (iisph.hpp). Simulation owns the shared state (StepState:
/// particles, walls, cell list, clock, counters), advances the clock and checks the result; a
/// solver owns its weights, parameters and scratch and turns (r^n, u^n) into (r^{n+1}, u^{n+1})
/// in the method's sequence of stages.
#pragma once

#include "engine/step_state.hpp"
#include "kernels/lattice.hpp"

#include <memory>

namespace wcmps {

class Solver {
  public:
    virtual ~Solver() = default;
    Solver() = default;
    Solver(const Solver&) = delete;
    Solver& operator=(const Solver&) = delete;

    /// Interaction radius of the method's widest operator [m]: the cell size is this plus the
    /// skin.
    virtual Real reach() const = 0;
    /// True for the weakly compressible method: it has an acoustic time-step limit, starts
    /// from a hydrostatically compressed lattice and lands on output times with a plain step.
    virtual bool weakly_compressible() const { return false; }
    /// The pressure (and what the method carries between steps) of the initial state, after
    /// the first sort (state.d complete, the cell list built at r^0).
    virtual void start(StepState& state) = 0;
    /// One step from t to t + dt; returns the step taken [s] (IISPH may halve dt).
    virtual Real step(StepState& state, Real dt) = 0;
};

/// The method's lattice constants into d (method.md §1.1, §3.1): re, n0 and the gradient's d/n0
/// from the density weight's lattice, lambda, n0_lap and 2d/(lambda n0_lap) from the Laplacian
/// weight's (the same lattice where one weight serves both).
void set_lattice_constants(Derived& d, Real re, const kernels::LatticeConstants& density,
                           const kernels::LatticeConstants& laplacian);

/// The solver of cfg.method. Fills the method's lattice constants in d (re, n0, lambda,
/// n0_lap, lattice_neighbours, grad_coef, lap_coef; method.md §1.1, §3.1, §5).
std::unique_ptr<Solver> make_solver(const CaseConfig& cfg, Derived& d);

}  // namespace wcmps
