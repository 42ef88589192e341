// SPDX-License-Identifier: MIT
/// \file
/// \brief Builds the particles of a scene: fluid blocks on a square lattice, and the walls of
/// every body (the tank, an optional gate, the solids of [solids]: one wall layer that carries
/// pressure + dummy layers behind it, method.md §1.7, §7 and §9: the wall layer is a closed
/// ring, corners included). The scene's parts: solids.hpp (bodies and their wetted boundary),
/// walls.hpp (wall and dummy particles), water.hpp (where water may start), geometry.hpp.
#pragma once

#include "engine/case/config.hpp"
#include "engine/particle_store.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace wcmps {

/// A body of the scene as the run reports it (engine/scene/solids.hpp has its geometry).
struct BodyInfo {
    std::string name;
    std::int32_t id = 0;  ///< the particles' Body field
    bool moving = false;
    std::array<Real, 2> about{};  ///< the point its moment is taken about [m]
};

/// The face a wall-layer particle's pressure acts on (method.md §7.4): its share of its body's
/// wetted outline and the offset to its nearest point of it, by the particle's Id.
struct FacePatch {
    std::int32_t id = 0;
    std::int32_t body = 0;
    Real length = 0;      ///< [m]
    Real dx = 0, dy = 0;  ///< face point minus particle [m]
    Real nx = 0, ny = 0;  ///< outward normal (from the water into the wall)
};

struct SceneInfo {
    int wall_layers = 0;  ///< wall layer + dummy layers
    Real length = 0;      ///< modelled inner tank length [m] (after truncation)
    bool truncated = false;
    std::string truncation_note;
    Real water_height = 0;      ///< tallest water column H (the reservoir depth h0) [m]
    Real dam_x = 0;             ///< dam position x0: the reservoir's face or the gate [m]
    Real downstream_depth = 0;  ///< depth h1 of a downstream layer (wet bed), 0 if dry [m]
    Index n_fluid = 0, n_wall = 0, n_dummy = 0, n_gate = 0;
    Real fluid_area = 0;  ///< n_fluid l0^2 [m^2]
    // Box of the background grid (open above: higher particles share its top row); a fluid
    // particle leaving [x_lo, x_hi] x [y_lo, inf) (the centre lines of the wall layers) has
    // escaped the tank. Gate particles above y_hi are removed.
    Real grid_x0 = 0, grid_y0 = 0, grid_x1 = 0, grid_y1 = 0;
    Real x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
    std::vector<BodyInfo> bodies;    ///< in id order: the tank, the gate, the solids
    std::vector<FacePatch> faces;    ///< of every wall-layer particle, in Id order
    std::vector<std::string> notes;  ///< what the set-up changed of the case (the banner)
};

/// Wall + dummy layers needed so that a fluid particle next to a wall has a full support of
/// radius re: ceil(re / l0), and at least 4 (one wall and three dummy layers, method.md §1.7).
int derived_wall_layers(Real re, Real l0, int requested);

/// Tallest water column of the case [m].
Real water_height(const CaseConfig& c);

/// The scene's extent without its particles: wall layers, reservoir depth, dam position,
/// downstream depth and the modelled channel length (tank.truncate), as build_scene finds them.
SceneInfo scene_extent(const CaseConfig& c, Real re);

/// Fill `store` (cleared first) with the particles of the case. `re` is the effective radius,
/// `stiffness` the Tait B [Pa] used for the hydrostatic initial compression.
/// `kappa` is the lattice's compression exponent (kernels::lattice_compression_exponent).
SceneInfo build_scene(const CaseConfig& c, Real re, Real stiffness, Real kappa,
                      ParticleStore& store);

/// Height above the block bottom of a lattice row at `eta` above it, after compressing a water
/// column of depth D to hydrostatic density: the local spacing is l0 (1 + a d)^(-1/gamma) (with
/// gamma replaced by kappa gamma for a discrete lattice, n ~ s^-kappa),
/// a = rho0 g / B, d = D - eta the depth (the weight above a row does not change with the
/// compression). Integrated exactly:
///   y'(eta) = [u0^(1-k) - u^(1-k)] / (a (1-k)),  u0 = 1 + a D,  u = 1 + a (D - eta),  k = 1/gamma
Real hydrostatic_row_height(Real eta, Real depth, Real a, Real gamma);

}  // namespace wcmps
