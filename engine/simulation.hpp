// SPDX-License-Identifier: MIT
/// \file
/// \brief The time loop's one step, shared by the three pressure solvers (key solver.method,
/// engine/solvers/): the state they share (particles, walls, cell list, clock, counters), the
/// time-step rule, the gate, the solver's step, and the checks for blow-up, solver failure and
/// escaping particles. The method's own sequence of stages is its solver's step().
#pragma once

#include "engine/case/config.hpp"
#include "engine/step_state.hpp"

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <string>
#include <vector>

namespace wcmps {

class Solver;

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

    const CaseConfig& config() const { return st_.cfg; }
    const Derived& derived() const { return st_.d; }
    const ParticleStore& particles() const { return st_.store; }
    ParticleStore& particles() { return st_.store; }
    const ParticleStore& last_good() const { return backup_; }
    Real last_good_time() const { return backup_time_; }
    long last_good_step() const { return backup_step_; }
    const CellList& cells() const { return st_.cells; }
    const CellGrid& grid() const { return st_.grid; }

    Real time() const { return st_.t; }
    long steps() const { return st_.steps; }
    Real last_dt() const { return dt_; }
    Real dt_min() const { return dt_min_; }
    Real dt_max_seen() const { return dt_max_seen_; }
    Real u_max() const { return u_max_; }
    Real density_error() const { return density_error_; }            ///< last step
    Real peak_density_error() const { return peak_density_error_; }  ///< over the run
    long long collisions() const { return st_.collisions; }
    long resorts() const { return st_.resorts; }
    Index count(Kind k) const;
    const std::vector<LostParticle>& lost() const { return lost_; }
    long outflow_count() const { return outflow_; }
    const PhaseTimes& phase_times() const { return st_.times; }
    const SolverStats& solver_stats() const { return st_.solver; }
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
    void set_interruptible(bool on) { st_.interruptible = on; }
    bool interruptible() const { return st_.interruptible; }

  private:
    void derive();
    void advance();  // the step itself
    void restore_scalars(const nlohmann::json& state);
    /// NaN, density error and Mach number of the fluid; sets u_max_ and the density errors.
    /// Returns the number of fluid particles outside the tank.
    Index check_fields();
    /// Drops gate particles risen out of the domain, counts outflow, records and removes
    /// escaped fluid within limits.max_lost_particles.
    void remove_escaped(Index escaped);
    void remove_instant_gate();

    StepState st_;
    std::unique_ptr<Solver> solver_;
    ParticleStore backup_;
    ParticleStore step_start_;  ///< the state at the start of an interruptible step
    Real backup_time_ = 0;
    long backup_step_ = 0;
    bool keep_backup_ = true;
    Real dt_ = 0, dt_min_ = 0, dt_max_seen_ = 0;
    Real u_max_ = 0;
    Real density_error_ = 0, peak_density_error_ = 0;
    long outflow_ = 0;
    bool gate_removed_ = false;
    Real stop_ = -1;
    std::vector<LostParticle> lost_;
};

}  // namespace wcmps
