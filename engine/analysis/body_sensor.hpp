// SPDX-License-Identifier: MIT
/// \file
/// \brief A wall-pressure sensor on any face of a body (probes.<name>.solid, .at): the pressure
/// over a face of the sensor's diameter along the body's wetted outline, centred where the
/// loader snapped it (method.md §7.4).
#pragma once

#include "engine/case/config.hpp"
#include "engine/particle_store.hpp"

namespace wcmps {

/// The sensor's mean pressure over its face [Pa]. source = "wall": the pressure of the body's
/// wall-layer particles within 1.5 l0 behind the face line and 2 l0 beyond its ends, each
/// carried to its point on the face with the hydrostatic gradient (p + rho0 g (y - y_face), 0 for
/// a particle at p <= 0, as the loads take it), interpolated linearly along the face and
/// averaged over it (at its centre for a point sensor; constant beyond the outermost
/// particles): on a vertical tank wall the reading of the tank's own wall sensors. source =
/// "fluid": the Shepard sums with the hydrostatic correction of probe_wall_pressure at
/// kSensorPointsPerL0 points per l0 of the face. 0 Pa where nothing is read (dry).
Real probe_body_pressure(const ParticleStore& s, const ProbeConfig& p, Real l0, Real re,
                         Real rho0_g);

}  // namespace wcmps
