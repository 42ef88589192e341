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

class ProbeSet {
  public:
    ProbeSet(const CaseConfig& c, const SceneInfo& scene);

    /// CSV header names: t_s, then <probe>_<quantity>_<unit>.
    std::vector<std::string> columns() const;
    /// Values of every probe for the current particles (SI units).
    std::vector<Real> evaluate(const ParticleStore& s) const;
    const std::vector<ProbeConfig>& probes() const { return probes_; }

  private:
    std::vector<ProbeConfig> probes_;
    Real l0_, length_;
};

}  // namespace wcmps
