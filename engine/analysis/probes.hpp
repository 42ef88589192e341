// SPDX-License-Identifier: MIT
/// \file
/// \brief Probes measured as the experiments measured them: water depth at a gauge, wall
/// pressure averaged over a sensor's diameter, surge-front position, residual column height.
#pragma once

#include "engine/case/config.hpp"
#include "engine/particle_store.hpp"
#include "engine/scene/scene.hpp"

#include <string>
#include <vector>

namespace wcmps {

/// Depth at gauge x from the fluid particles in the strip |x_j - x| < width/2 [m]. The strip is
/// clipped to the fluid domain [0, length] (length: the modelled tank length, the right wall's
/// face): a gauge closer than width/2 to a wall measures the strip that lies in the water.
/// Surface method: the top of the water column connected to the floor, scanning upwards and
/// stopping at the first vertical gap wider than one spacing (spray above is not water depth);
/// the surface is l0/2 above the highest particle centre. Volume method: n_strip l0^2 / w, w the
/// clipped width (the particles counted are those of the unclipped strip, so that one that
/// strayed through a wall face is still water in the strip).
/// Over a bed (`bed` > 0: the top of the solid under the gauge, method.md §7.4) the surface
/// method scans up from the bed and reads the depth above it; the volume method's water area
/// over the strip's width is already the mean depth above the bed.
Real probe_depth(const ParticleStore& s, Real x, Real width, Real length, Real l0,
                 DepthMethod method, Real bed = 0);

/// A wall pressure sensor's face: the segment x = face, y_lo <= y <= y_hi of a wall [m].
struct SensorFace {
    Real face = 0;  ///< x of the wall face: 0 (left wall) or the modelled tank length [m]
    Real y_lo = 0;  ///< lower end of the face on the wall (>= 0, the floor) [m]
    Real y_hi = 0;  ///< upper end (y_lo for a point sensor) [m]
};

/// The face of a sensor of centre height y and diameter d [m] on `wall` of a tank of modelled
/// length `length` and wall height `top`: the part of [y - d/2, y + d/2] that lies on the wall,
/// [0, top] (a face reaching below the floor measures the part of it above the floor).
SensorFace sensor_face(WallSide wall, Real length, Real top, Real y, Real d);

/// Quadrature points per sensor face: the midpoint rule at spacing <= l0 / kSensorPointsPerL0.
inline constexpr int kSensorPointsPerL0 = 4;

/// Mean pressure over a sensor's face [Pa] from the wall layer (source = "wall", the default):
/// the mean over [y_lo, y_hi] of the piecewise-linear interpolant of the pressures of the
/// wall-layer particles of that wall (tank body), by height; at y_lo for a point sensor. 0 Pa
/// if the wall has no wall-layer particle. The reasons are in probes.cpp.
Real probe_wall_layer_pressure(const ParticleStore& s, const SensorFace& f, Real l0);

/// The mean over [lo, hi] of the piecewise-linear interpolant of `samples` (t_j, p_j), constant
/// beyond the outermost (sorted here), integrated exactly piece by piece; its value at lo for
/// hi <= lo, 0 without samples. The wall sensors' reading along a face (eq. (2) of probes.cpp).
Real interpolant_mean(std::vector<std::pair<Real, Real>>& samples, Real lo, Real hi);

/// Mean pressure over a sensor's face [Pa], interpolated from the fluid (source = "fluid"). At
/// each of n = max(1, ceil((y_hi - y_lo) kSensorPointsPerL0 / l0)) midpoints y_k of the face
/// (one point for a point sensor):
///   p_k = sum_f w_fk (p_f + rho0 g (y_f - y_k)) / sum_f w_fk,  w_fk = (1 - r_fk/re)^3 (r < re)
/// over the fluid particles f within re of the point, at least min(0, min_f p_f); 0 Pa where
/// no fluid particle lies within re (a dry wall). The reading is the mean of the p_k. The
/// reasons and limits are in probes.cpp. rho0_g = rho0 g [Pa/m], re the support radius [m].
Real probe_wall_pressure(const ParticleStore& s, const SensorFace& f, Real l0, Real re,
                         Real rho0_g);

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
    /// for each solid of [solids] <solid>_Fx_N_per_m, <solid>_Fy_N_per_m and <solid>_Mz_Nm_per_m
    /// (body_load), then always E_kin_J_per_m and E_pot_J_per_m (fluid_energy: what the
    /// remedies dissipate).
    std::vector<std::string> columns() const;
    /// Values of every time-series probe for the current particles (SI units), then the two
    /// energies.
    std::vector<Real> evaluate(const ParticleStore& s) const;
    /// Time-series probes (columns of probes.csv) and profile probes.
    const std::vector<ProbeConfig>& series() const { return series_; }
    const std::vector<ProbeConfig>& profiles() const { return profiles_; }
    /// The solids whose loads are columns of probes.csv: solid k's Fx, Fy, Mz are the columns
    /// 1 + series().size() + 3 k, + 1, + 2.
    const std::vector<BodyInfo>& loaded() const { return loaded_; }
    /// A profile probe at the current particles.
    Profile evaluate_profile(const ProbeConfig& p, const ParticleStore& s) const;
    /// Coordinate and value column names of a profile probe.
    std::pair<std::string, std::string> profile_columns(const ProbeConfig& p) const;

  private:
    std::vector<ProbeConfig> series_, profiles_;
    std::vector<BodyInfo> loaded_;           ///< the solids whose load is measured
    std::vector<FacePatch> faces_;           ///< every wall-layer particle's face
    std::vector<std::int32_t> patch_of_id_;  ///< Id -> index in faces_ (-1: none)
    Real l0_, length_;
    Real mass_, g_;  ///< fluid particle mass [kg/m] and gravity [m/s^2]
    Real top_;       ///< wall height [m] (the sensor faces end there)
    Real re_;        ///< support radius of the pressure sensors' interpolation [m]
    Real rho0_g_;    ///< rho0 g [Pa/m]
};

}  // namespace wcmps
