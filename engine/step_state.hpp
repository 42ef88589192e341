// SPDX-License-Identifier: MIT
/// \file
/// \brief What a pressure solver's step reads and writes (engine/solvers/): the case, the derived
/// constants, the particles, the background grid and its cell list, the clock, the counters and
/// the timers, with the helpers every method's step uses (sorting, polling for a stop, raising a
/// failure). Simulation owns one; each solver keeps only its own weights, parameters and scratch.
#pragma once

#include "engine/case/config.hpp"
#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"
#include "engine/scene/scene.hpp"

#include <omp.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace wcmps {

/// Everything the engine derives from the case (printed at start, recorded in the summary).
struct Derived {
    Real l0 = 0;      ///< particle spacing [m]
    Real re = 0;      ///< effective radius [m]
    Real n0 = 0;      ///< lattice number density [1]
    Real lambda = 0;  ///< Laplacian correction [m^2] (of the Laplacian weight)
    Real n0_lap = 0;  ///< lattice number density of the Laplacian weight [1] (= n0 but for mps)
    int lattice_neighbours = 0;
    Real kappa = 1;  ///< lattice compression exponent, n ~ s^-kappa [1]
    Real c0 = 0;     ///< sound speed [m/s]
    bool c0_derived = false;
    Real stiffness = 0;  ///< Tait B = rho0 c0^2 / gamma [Pa]
    /// Hydrostatic PND gradient n0 g / c0^2 [1/m]: the n^H of the hydrostatic-corrected PND
    /// diffusion (method.md §4.2), n_j - n_i = -n0 g (y_j - y_i) / c0^2 at rest.
    Real hydro_pnd = 0;
    Real grad_coef = 0;    ///< d / n0 [1]
    Real lap_coef = 0;     ///< 2d / (lambda n0) [1/m^2]
    Real cell_size = 0;    ///< background cell size = re + skin [m]
    Real skin = 0;         ///< allowed displacement margin of the cell list [m]
    Real dt_acoustic = 0;  ///< C l0 / c0 [s]
    Real dt_body = 0;      ///< 0.25 sqrt(l0/g) [s]
    SceneInfo scene;
};

/// Why a run stopped early: what, when and where.
struct Failure {
    std::string kind;  ///< "nan", "escape", "density", "velocity", "solver"
    std::string message;
    Real t = 0;
    long step = 0;
    std::int32_t id = -1;
    Real x = 0, y = 0;
};

class SimulationFailure : public std::runtime_error {
  public:
    explicit SimulationFailure(Failure f) : std::runtime_error(f.message), failure_(std::move(f)) {}
    const Failure& failure() const { return failure_; }

  private:
    Failure failure_;
};

/// Accumulated wall time per phase [s].
struct PhaseTimes {
    double sort = 0, viscous = 0, sps = 0, predictor = 0, density = 0, eos = 0, pmin = 0,
           gradient = 0, corrector = 0, collision = 0, checks = 0;
    // Implicit MPS: Poisson-equation assembly, preconditioner set-up, iterations.
    double ppe_assembly = 0, ppe_setup = 0, ppe_solve = 0;
    // IISPH: boundary volume, density, d_ii, rho_adv and a_ii; Jacobi iterations.
    double iisph_setup = 0, iisph_solve = 0;
    double total() const {
        return sort + viscous + sps + predictor + density + eos + pmin + gradient + corrector +
               collision + checks + ppe_assembly + ppe_setup + ppe_solve + iisph_setup +
               iisph_solve;
    }
};

/// Iteration statistics of the implicit solvers over the run (zero for WC-MPS).
struct SolverStats {
    long solves = 0;           ///< pressure solves (one per step)
    long long iterations = 0;  ///< iterations over all solves
    int max_iterations = 0;    ///< of the worst solve
    double last_residual = 0;  ///< mps: relative residual; iisph: average density error [1]
    double max_residual = 0;   ///< the largest over the run [1]
    long not_converged = 0;    ///< iisph: steps that stopped at the iteration cap
    long fallbacks = 0;        ///< mps: solves that needed another solver than the first
    long rows = 0;             ///< mps: unknowns of the last system
    long retries = 0;          ///< iisph: steps redone with half the time step
};

/// Adds the wall time of its scope to a PhaseTimes entry [s].
class ScopedTimer {
  public:
    explicit ScopedTimer(double& acc) : acc_(acc), t0_(omp_get_wtime()) {}
    ~ScopedTimer() { acc_ += omp_get_wtime() - t0_; }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;

  private:
    double& acc_;
    double t0_;
};

/// The state shared by Simulation and its solver.
struct StepState {
    explicit StepState(const CaseConfig& c) : cfg(c) {}

    CaseConfig cfg;
    Derived d;
    ParticleStore store;
    CellGrid grid;
    CellList cells;

    Real t = 0;                ///< time of the state [s]
    long steps = 0;            ///< steps taken
    Real nut_max = 0;          ///< largest eddy viscosity of the last step [m^2/s]
    Real dt_scale = 1;         ///< IISPH: factor on the CFL step after a retry [1]
    long long collisions = 0;  ///< collision corrections over the run
    long resorts = 0;          ///< extra sorts within a step
    bool interruptible = false;
    PhaseTimes times;
    SolverStats solver;

    /// Sort every persistent field (all_fields: every field) by the cell of (x, y) and build the
    /// cell list; a particle outside the grid is a SimulationFailure ("escape").
    void sort_cells(const Real* x, const Real* y, bool all_fields);
    /// Re-sort at the positions (fx, fy) if a particle moved more than half the skin since the
    /// sort of the step (disp2: its largest squared displacement [m^2]).
    void resort_if_moved(Real disp2, RealField fx, RealField fy);
    /// poll_stop() when the step is interruptible (engine/stop.hpp).
    void poll(const char* where) const;
    /// Throw SimulationFailure: "what at t = .. s (step ..)[, particle id at (x, y) m][; hint]"
    /// (i < 0: no particle).
    [[noreturn]] void raise_failure(const std::string& kind, Index i, const std::string& what,
                                    const std::string& hint = "") const;
    /// Vertical speed of the gate at time t [m/s] (0 before the lift and for an instant gate).
    Real gate_velocity(Real t) const;
    /// The still-water level of the block that holds (x, y) (its surface layer included), or y
    /// [m].
    Real water_top(Real x, Real y) const;

    std::vector<Index> index_of_id;  ///< current index of each original id (-1: removed)
    std::vector<Index> targets;      ///< particles visited by the collision pass
};

}  // namespace wcmps
