// SPDX-License-Identifier: MIT
/// \file
/// \brief Pair-wise collision step for particles closer than a collision distance
/// (Koshizuka, Nobe & Oka 1998; method.md §1.6 item 6 and §9).
///
/// For each fluid particle i and each neighbour j with 0 < r_ij < d_c that approaches i
/// (v_n = (u_j - u_i).e_ij < 0, e_ij = (r_j - r_i)/r_ij), the approaching normal component of
/// the relative velocity is reversed with restitution e:
///   fluid j (equal masses):      du_i += (1 + e)/2 v_n e_ij
///   wall or dummy j (fixed):     du_i += (1 + e)   v_n e_ij
/// Gather form with the pre-collision velocities: pair updates are equal and opposite between
/// fluid particles, so linear momentum is conserved, and the result is thread-count independent.
///
/// Wall-face collision: a pair collision acts only along the pair axis, so a fluid particle
/// moving parallel to the line of two wall particles can slip into the gap between them (seen
/// with free-surface particles, p = 0, at the impact wall). The wall is therefore also a surface:
/// wall-layer particles carry their outward normal n_w, and a fluid particle whose centre is
/// closer than d_c to the wall-layer line, s = (r_i - r_w).n_w > -d_c for a wall-layer
/// neighbour within l0 (= 2 d_c), and that moves into the wall, (u_i - u_w).n > 0, has that
/// normal velocity reversed with restitution e (n: the mean normal of those neighbours).
#pragma once

#include "engine/cell_list.hpp"
#include "engine/types.hpp"

#include <cstdint>

namespace wcmps::kernels {

/// Velocity changes du, dv [m/s] of fluid particles (0 for others).
/// Returns the number of colliding pairs seen from fluid targets. If `targets` is given, only
/// the `n_targets` particles it lists are computed (du, dv of the others are not written).
long long collision(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                    const std::int32_t* kind, const Real* wall_nx, const Real* wall_ny,
                    const CellListView& cells, Real distance, Real restitution, Real* du, Real* dv,
                    const Index* targets = nullptr, Index n_targets = 0);

}  // namespace wcmps::kernels
