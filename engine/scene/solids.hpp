// SPDX-License-Identifier: MIT
/// \file
/// \brief The bodies of a scene and the boundary the water can wet (docs/method.md §7.1, §7.2):
/// the tank (body 0), the gate (body 1) and every solid of [solids] that is not a part of
/// another (bodies 2, 3, ... in name order), each a region of the plane; and the pieces of their
/// outlines that face the water, each with the body it belongs to.
#pragma once

#include "engine/case/config.hpp"
#include "engine/scene/geometry.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace wcmps::scene {

/// Body ids the engine gives the tank and the gate; the solids follow from kFirstSolidBody.
inline constexpr std::int32_t kTankBody = 0;
inline constexpr std::int32_t kGateBody = 1;
inline constexpr std::int32_t kFirstSolidBody = 2;

/// Where the scene's shapes are closed and drawn: the modelled tank and its wall thickness.
struct SceneFrame {
    Real l0 = 0;      ///< particle spacing [m]
    Real length = 0;  ///< modelled inner tank length L [m]
    Real top = 0;     ///< height of the side walls (their lattice top) [m]
    Real wall = 0;    ///< thickness of the wall band, layers x l0 [m]
    bool right_wall = true;
};

/// The frame of a case: `length` the modelled tank length, `layers` the wall + dummy layers.
SceneFrame scene_frame(const CaseConfig& c, Real length, int layers);

/// A body: a region, and how its particles are placed.
struct Body {
    std::string name;
    std::int32_t id = 0;
    Region region;
    bool moving = false;  ///< moves with a prescribed motion (the gate): its own lattice
    Point origin{0, 0};   ///< its lattice: nodes at origin + ((i + 1/2) l0, (j + 1/2) l0)
};

/// The region of solids[k] as drawn: its shape (closed lines to the frame's outer faces, a
/// circle within l0 / 100), rotated, shifted, then united with its `add` and cut by its
/// `subtract` solids, drawn the same way. Throws GeometryError whose text begins with the key
/// at fault ("solids.<name>.<key>: ..."): an invalid shape, an unknown or circular name, a
/// result of zero area.
Region solid_region(const std::vector<SolidConfig>& solids, std::size_t k, const SceneFrame& f);

/// Whether solids[k] is named in another solid's add or subtract (then it is a part, not a
/// body).
bool is_part(const std::vector<SolidConfig>& solids, std::size_t k);

/// The bodies of a case, in id order: the tank, the gate if there is one, the solids.
std::vector<Body> scene_bodies(const CaseConfig& c, const SceneFrame& f);

/// A piece of the wetted boundary: the water side is on the segment's right, the body's
/// solid on its left.
struct WetSegment {
    Segment s;
    std::int32_t body = 0;
};

/// The wetted boundary of the bodies: for the bodies at rest, the outline of their union
/// inside the tank's inner box [0, L] x [0, inf) (outer faces and the tops of the side walls
/// are not wetted), each piece given to the body whose outline it lies on (the lowest id where
/// two coincide); for a moving body, its whole outline inside that box (it moves away from
/// whatever it touches at the start).
std::vector<WetSegment> wetted_boundary(const std::vector<Body>& bodies, const SceneFrame& f);

/// The height of the bed at x [m]: the top of the part of `solid` (the bodies at rest) on the
/// vertical through x that holds the floor (y = 0 from below); 0 if none rises above the floor.
Real bed_height(const Region& solid, Real x, const SceneFrame& f);

/// The union of the regions of the bodies at rest.
Region fixed_union(const std::vector<Body>& bodies);

}  // namespace wcmps::scene
