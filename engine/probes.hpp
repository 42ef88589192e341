// SPDX-License-Identifier: MIT
/// \file
/// \brief Probes measured as the experiments measured them: water depth at a gauge, wall
/// pressure averaged over a sensor's diameter, surge-front position, residual column height.
#pragma once

#include "engine/case_config.hpp"
#include "engine/particle_store.hpp"
#include "engine/scene.hpp"

#include <string>
#include <vector>

namespace wcmps {

/// Depth at gauge x from the fluid particles in the strip |x_j - x| < width/2 [m].
/// Surface method: the top of the water column connected to the floor, scanning upwards and
/// stopping at the first vertical gap wider than one spacing (spray above is not water depth);
/// the surface is l0/2 above the highest particle centre. Volume method: n_strip l0^2 / width.
Real probe_depth(const ParticleStore& s, Real x, Real width, Real l0, DepthMethod method);

/// Mean pressure over a wall sensor of centre height y and diameter D [Pa]. Wall source: the
/// wall-layer particles of that wall with |y_j - y| <= D/2. Fluid source: fluid particles
/// within 2 l0 of the wall face with |y_j - y| <= D/2 (0 when none).
Real probe_wall_pressure(const ParticleStore& s, WallSide wall, Real length, Real y, Real d,
                         Real l0, PressureSource source);

/// Surge-front position: the largest x of a fluid particle that has another fluid particle
/// within 1.5 l0 (isolated drops ahead of the front do not count) [m].
Real probe_front(const ParticleStore& s, Real l0);

/// Bore position on a wet bed: the largest x where the water depth (volume method, strips of
/// `width` along x) exceeds `threshold`, interpolated between strip centres [m].
Real probe_bore(const ParticleStore& s, Real width, Real threshold, Real l0);

/// A profile: coordinate (x or y) [m] and value (depth [m] or velocity [m/s]).
struct Profile {
    std::vector<Real> coord;
    std::vector<Real> value;
};

/// Water depth (volume method) in strips of `width` between x_min and x_max.
Profile probe_surface_profile(const ParticleStore& s, Real x_min, Real x_max, Real width, Real l0);

/// Mean horizontal velocity of the fluid in |x_j - x| < width/2, in layers of height l0 from
/// the floor up (layers without water are left out).
Profile probe_velocity_profile(const ParticleStore& s, Real x, Real width, Real l0);

/// Mechanical energy of the fluid per metre of depth [J/m]: each fluid particle carries the
/// mass rho0 l0^2 [kg/m]; potential energy from the floor y = 0.
struct MechanicalEnergy {
    Real kinetic = 0;    ///< sum m |u|^2 / 2 [J/m]
    Real potential = 0;  ///< sum m g y [J/m]
};
MechanicalEnergy fluid_energy(const ParticleStore& s, Real particle_mass, Real g);

class ProbeSet {
  public:
    ProbeSet(const CaseConfig& c, const SceneInfo& scene);

    /// CSV header names of the time-series probes: t_s, then <probe>_<quantity>_<unit>, then
    /// always E_kin_J_per_m and E_pot_J_per_m (fluid_energy: what the remedies dissipate).
    std::vector<std::string> columns() const;
    /// Values of every time-series probe for the current particles (SI units), then the two
    /// energies.
    std::vector<Real> evaluate(const ParticleStore& s) const;
    /// Time-series probes (columns of probes.csv) and profile probes.
    const std::vector<ProbeConfig>& series() const { return series_; }
    const std::vector<ProbeConfig>& profiles() const { return profiles_; }
    /// A profile probe at the current particles.
    Profile evaluate_profile(const ProbeConfig& p, const ParticleStore& s) const;
    /// Coordinate and value column names of a profile probe.
    std::pair<std::string, std::string> profile_columns(const ProbeConfig& p) const;

  private:
    std::vector<ProbeConfig> series_, profiles_;
    Real l0_, length_;
    Real mass_, g_;  ///< fluid particle mass [kg/m] and gravity [m/s^2]
};

}  // namespace wcmps
