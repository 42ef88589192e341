// SPDX-License-Identifier: MIT
/// \file
/// \brief The loads of the water on a scene's bodies (method.md §7.4): the force per metre of
/// span and the moment about a point, from the pressure of the wall layer on its faces.
#pragma once

#include "engine/particle_store.hpp"
#include "engine/scene/scene.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace wcmps {

/// The water's load on a body per metre of span (method.md §7.4): force [N/m] and moment about
/// a point [N m / m], counter-clockwise positive.
struct BodyLoad {
    Real fx = 0, fy = 0, mz = 0;
};

/// The load on body `body` from the pressure of its wall-layer particles, each acting on its
/// face (FacePatch): p_f = p + rho0 g (y - y_f) at its face point (the hydrostatic part of the
/// pressure's change between the particle and the face, as the dummies take it; 0 where the
/// particle has none), times its share of the outline, along its normal; the moment about
/// `about` from the face points. `patch_of_id` maps a particle's Id to its patch (or -1).
/// `keep`, if given, chooses the patches by their face point (a part of the body's outline).
BodyLoad body_load(const ParticleStore& s, const std::vector<FacePatch>& faces,
                   const std::vector<std::int32_t>& patch_of_id, std::int32_t body,
                   std::array<Real, 2> about, Real rho0_g, bool (*keep)(Real x, Real y) = nullptr);

/// The patch index of every particle Id (-1 for none), for body_load.
std::vector<std::int32_t> patches_by_id(const std::vector<FacePatch>& faces);

}  // namespace wcmps
