// SPDX-License-Identifier: MIT
/// \file
/// \brief The time step of the three pressure solvers on the same particles, walls, cell list and
/// probes (key solver.method): WC-MPS (method.md §1.6: Morton sort and cell list at r^n;
/// predictor with gravity, viscosity and SPS; number density at the predicted positions;
/// equation of state; pressure-gradient corrector; optional collision), implicit MPS (§3.1:
/// the equation of state replaced by a pressure Poisson equation, step_mps.cpp) and IISPH (§5,
/// step_iisph.cpp); then the checks for blow-up, solver failure and escaping particles.
#pragma once

#include "engine/case_config.hpp"
#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"
#include "engine/scene.hpp"
#include "kernels/pressure.hpp"
#include "kernels/weight.hpp"

#include <nlohmann/json_fwd.hpp>

#include <memory>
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

/// Effective radius re of the method's number density [m] (method.md §1.1, §3.1, §5).
Real effective_radius(const CaseConfig& c);
/// Sound speed c0 [m/s]: eos.sound_speed, else the rule of method.md §1.8.
Real sound_speed(const CaseConfig& c);
/// Acoustic time-step limit C l0 / c0 of WC-MPS [s] (infinite for the implicit methods).
Real acoustic_dt(const CaseConfig& c);
/// Body-force time-step limit 0.25 sqrt(l0 / g) [s].
Real body_force_dt(const CaseConfig& c);
/// Upper bound of every time step of the run, from the limits that do not depend on the flow
/// (time.dt_max, acoustic, body force, laminar viscosity) [s].
Real dt_upper_bound(const CaseConfig& c);

struct LostParticle {
    std::int32_t id;
    Real t, x, y;
    std::string reason;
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

class Simulation {
  public:
    static constexpr long kBackupInterval = 20;  ///< steps between copies of the last good state

    explicit Simulation(const CaseConfig& cfg);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    /// Advance one time step. Throws SimulationFailure on a blow-up or too many lost particles
    /// (the particles are then in the failed state; `last_good()` holds the state before it).
    void step();

    const CaseConfig& config() const { return cfg_; }
    const Derived& derived() const { return d_; }
    const ParticleStore& particles() const { return store_; }
    ParticleStore& particles() { return store_; }
    const ParticleStore& last_good() const { return backup_; }
    Real last_good_time() const { return backup_time_; }
    long last_good_step() const { return backup_step_; }
    const CellList& cells() const { return cells_; }
    const CellGrid& grid() const { return grid_; }

    Real time() const { return t_; }
    long steps() const { return steps_; }
    Real last_dt() const { return dt_; }
    Real dt_min() const { return dt_min_; }
    Real dt_max_seen() const { return dt_max_seen_; }
    Real u_max() const { return u_max_; }
    Real density_error() const { return density_error_; }            ///< last step
    Real peak_density_error() const { return peak_density_error_; }  ///< over the run
    long long collisions() const { return collisions_; }
    long resorts() const { return resorts_; }
    Index count(Kind k) const;
    const std::vector<LostParticle>& lost() const { return lost_; }
    long outflow_count() const { return outflow_; }
    const PhaseTimes& phase_times() const { return times_; }
    const SolverStats& solver_stats() const { return solver_; }
    /// Keep a copy of the state before each step (for the last good snapshot). Default on.
    void keep_last_good(bool on) { keep_backup_ = on; }

    /// The scalar state of the engine (time, step, dt history, maxima that set the next dt,
    /// counters, lost particles) as JSON text, for a checkpoint (io/checkpoint.hpp). Together
    /// with the non-scratch particle fields it is everything the next step depends on.
    std::string save_state() const;
    /// Continue from a checkpoint: the particles (every non-scratch field) and save_state()'s
    /// text. The Simulation must have been built from the same case. Throws std::runtime_error
    /// if the state does not fit it.
    void restore_state(const ParticleStore& particles, const std::string& state);

    /// The time step the next call to step() will take [s].
    Real next_dt() const;
    /// Make the time step land exactly on `t` (a snapshot or profile time) if it would pass it.
    void set_stop(Real t) { stop_ = t; }
    /// With `on`, step() keeps a copy of the state at its start and polls for a stop request
    /// (engine/stop.hpp) between its stages and inside the implicit solvers' iterations; a stop
    /// then rolls the step back and throws StopRequested. For steps that take long (the run
    /// loop turns it on when a step takes more than a quarter of a second): the copy costs
    /// about 5 % of a step at 10^4 particles.
    void set_interruptible(bool on) { interruptible_ = on; }
    bool interruptible() const { return interruptible_; }

  private:
    struct Implicit;  // state of the implicit solvers (Eigen system, SPH kernel), see .cpp

    void derive();
    void advance();                      // the step itself
    void poll(const char* where) const;  // poll_stop() when interruptible
    void restore_scalars(const nlohmann::json& state);
    void step_wcmps(Real dt);
    void step_mps(Real dt);  // step_mps.cpp
    template <class Weight>
    void step_mps_with(Real dt, const Weight& wd, const Weight& wl);  // step_mps.cpp
    bool step_iisph(Real dt, int attempt);                            // step_iisph.cpp
    void init_iisph();                                                // step_iisph.cpp
    void boundary_volumes(Real* vb);                                  // step_iisph.cpp
    void collide(Real dt, Real disp2b, Real shift2);
    void dummy_pressure_from_walls(const Real* ys);
    /// Pressure-gradient corrector shared by WC-MPS and implicit MPS: a_p = -grad p / rho0 at
    /// r*, u^{n+1} = u* + theta dt a_p, r^{n+1} = r^n + dt u^{n+1}. Returns the largest squared
    /// displacement from r^n and from r*.
    template <class Weight>
    Real predict(Real dt, const Weight& w, Real theta);
    /// Re-sort at the positions (fx, fy) if a particle moved more than half the skin since the
    /// sort of the step (disp2: its largest squared displacement [m^2]).
    void resort_if_moved(Real disp2, RealField fx, RealField fy);
    template <class Weight>
    void gradient_and_corrector(Real dt, const Weight& w, Real theta, Real& disp2b, Real& shift2);
    void sort_cells(const Real* x, const Real* y, bool all_fields);
    void check_state();
    /// Throw SimulationFailure: "what at t = .. s (step ..)[, particle id at (x, y) m][; hint]"
    /// (i < 0: no particle).
    [[noreturn]] void raise_failure(const std::string& kind, Index i, const std::string& what,
                                    const std::string& hint = "") const;
    void remove_particles(const std::vector<Index>& idx, const std::vector<std::string>& why,
                          bool outflow);
    Real gate_velocity(Real t) const;
    void compute_pressure(const Real* xs, const Real* ys);
    void init_continuity_pnd();
    void hydrostatic_guess();
    Real water_top(Real x, Real y) const;
    void shift_particles(Real dt);

    CaseConfig cfg_;
    Derived d_;
    kernels::CubicWeight w_{1.0};
    kernels::CubicWeight wdc_{1.0};  ///< implicit MPS: number density, gradient, sources
    kernels::CubicWeight wlc_{1.0};  ///< implicit MPS: Laplacian
    std::unique_ptr<Implicit> implicit_;
    kernels::EosParams eos_;
    ParticleStore store_;
    ParticleStore backup_;
    ParticleStore step_start_;  ///< the state at the start of an interruptible step
    bool interruptible_ = false;
    Real backup_time_ = 0;
    long backup_step_ = 0;
    bool keep_backup_ = true;
    CellGrid grid_;
    CellList cells_;

    Real t_ = 0, dt_ = 0, dt_min_ = 0, dt_max_seen_ = 0;
    /// IISPH: factor on the CFL step after a retry (halved per retry, back to 1 by 1.25x per
    /// step), and the warm-start pressure of the step's first attempt, by particle id.
    Real dt_scale_ = 1;
    std::vector<std::int32_t> retry_id_;
    std::vector<Real> retry_p_;
    long steps_ = 0;
    Real u_max_ = 0, nut_max_ = 0;
    Real density_error_ = 0, peak_density_error_ = 0;
    long long collisions_ = 0;
    long resorts_ = 0;
    long outflow_ = 0;
    bool gate_removed_ = false;
    Real stop_ = -1;
    std::vector<LostParticle> lost_;
    std::vector<Index> index_of_id_;  ///< current index of each original id (-1: removed)
    std::vector<Index> targets_;      ///< particles visited by the collision pass
    PhaseTimes times_;
    SolverStats solver_;
};

}  // namespace wcmps
