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

#include "engine/core/cell_list_view.hpp"
#include "engine/core/types.hpp"
#include "kernels/kinds.hpp"

#include <cstdint>

namespace wcmps::kernels {

/// Velocity changes du, dv [m/s] of fluid particles (0 for others).
/// Returns the number of colliding pairs seen from fluid targets. With n_targets < 0 (the
/// default) every particle is a target; with n_targets >= 0 only the n_targets particles that
/// `targets` lists are computed, none for an empty list (du, dv of the others are not written).
/// `kind_real`: the kinds as Real numbers (kernels/kinds.hpp).
long long collision(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                    const Real* kind_real, const Real* wall_nx, const Real* wall_ny,
                    const CellListView& cells, Real distance, Real restitution, Real* du, Real* dv,
                    const Index* targets = nullptr, Index n_targets = -1);

/// Parameters of the dynamic pair-wise collision (DPC) of Jandaghian et al. 2021 (method.md §4.4).
struct DpcParams {
    Real l0;      ///< particle spacing [m]
    Real reach;   ///< pairs closer than this interact (0.85 l0 in PolyMPS) [m]
    Real re;      ///< effective radius of the weight w = (1 - r/re)^3 [m]
    Real lambda;  ///< lambda_c of the background pressure [1]
    Real p_min;   ///< lower bound of the background pressure [Pa]
    Real p_max;   ///< largest fluid pressure of the step (bound lambda_c p_max) [Pa]
    Real dt;      ///< time step [s]
    Real rho0;    ///< reference density [kg/m^3]
};

/// Velocity changes du, dv [m/s] of the fluid particles of the dynamic pair-wise collision
/// (method.md §4.4), for every pair with r_ij < reach (j fluid, wall or dummy; u_ij = u_i - u_j,
/// r_ij = r_i - r_j, eta = 0.1 l0):
///   approaching (u_ij.r_ij < 0): du_i += -k_ij f_m (u_ij.r_ij) / (r^2 + eta^2) r_ij
///     with f_m = 1/2 for a fluid j (equal masses: the pair's momentum is conserved) and 1 for
///     a fixed wall or dummy j;
///   otherwise:                  du_i += (dt/rho0) p^b_ij r_ij / (r^2 + eta^2)
///     with p^b_ij = chi_ij clamp(lambda |p_i + p_j|, p_min, lambda p_max),
///   chi_ij = sqrt(w(r)/w(l0/2)), k_ij = chi_ij for r >= l0/2 and 1 below.
/// Returns the number of approaching pairs. Gather form; thread-count independent.
/// `kind`: the kinds as Real (kernels/kinds.hpp).
long long dpc(Index n, const Real* x, const Real* y, const Real* u, const Real* v, const Real* p,
              const Real* kind, const CellListView& cells, const DpcParams& prm, Real* du,
              Real* dv);

}  // namespace wcmps::kernels
