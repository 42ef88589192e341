// SPDX-License-Identifier: MIT
/// \file
/// \brief The wall and dummy particles of a scene's bodies (docs/method.md §7.2): the lattice
/// nodes a body covers within the wall band of its wetted boundary, the wall layer where a node
/// lies within l0 of that boundary in the maximum norm, dummies behind it, each with its body
/// and, for the wall layer, the outward normal (from the water into the wall).
#pragma once

#include "engine/scene/solids.hpp"

#include <cstdint>
#include <vector>

namespace wcmps::scene {

struct WallNode {
    Real x = 0, y = 0;  ///< [m]
    std::int32_t body = 0;
    bool wall = false;    ///< the wall layer (else a dummy)
    Real nx = 0, ny = 0;  ///< outward unit normal of a wall-layer node (0 for a dummy)
    /// A wall-layer node's share of its body's wetted outline [m] (the points of the outline
    /// nearer to it than to any other wall-layer node of the body), and the offset from the node
    /// to its nearest point of that outline [m]: the face the node's pressure acts on, for the
    /// loads on the body (method.md §7.4). 0 for a dummy.
    Real face_length = 0, face_dx = 0, face_dy = 0;
};

/// The smallest distance the wall particles keep from each other [in l0]: nodes of one lattice
/// are l0 apart; of two lattices (the tank's right wall off the origin's lattice, a moving body,
/// a solid overlapping the tank's right wall) a node that would come closer than this to one
/// already placed is left out (the tank's right wall never is: its nodes keep more than l0/2
/// from the floor's, whose last node lies below x = L).
inline constexpr Real kMinWallGap = 0.5;

/// The wall and dummy nodes of the bodies, `layers` deep behind the wetted boundary `wet`
/// (wetted_boundary()). A node of a body at rest is one of its lattice nodes covered by the
/// union of the bodies at rest, a node of a moving body one of its own lattice covered by its
/// region. Its depth is its distance to the nearest wetted segment in the maximum norm, d;
/// layer floor(d / l0) + 1: the wall layer is layer 1, dummies 2 .. layers, deeper nodes are
/// left out. Its body and normal are those of the Euclidean nearest wetted segment (of its
/// own body, for a moving one); the normal points from that nearest point to the node (the
/// segment's inward normal for a node on it). The tank's nodes come first, in the order of
/// the walls before scenes (the floor layer by layer, then the side walls row by row, the right
/// wall on the lattice of its own face at x = L), then the other bodies at rest row by row,
/// then the moving ones.
std::vector<WallNode> wall_nodes(const std::vector<Body>& bodies,
                                 const std::vector<WetSegment>& wet, const SceneFrame& f,
                                 int layers);

/// Each wall-layer node's share of its body's wetted outline and its face point (WallNode's
/// face_length, face_dx, face_dy): the outline sampled at l0/16 per sample, each sample given to
/// the nearest wall-layer node of its body.
void share_faces(std::vector<WallNode>& nodes, const std::vector<WetSegment>& wet, Real l0);

}  // namespace wcmps::scene
