// SPDX-License-Identifier: MIT
/// \file
/// \brief The particle-wise updates of a step (no neighbour loop): the predictor and the
/// corrector of the MPS methods (method.md §1.6 steps 2 and 5), the velocity changes of the
/// collision passes (§1.6 step 6, §4.4), Fickian shifting (§4.3), and the reductions the time
/// step needs. Walls and dummies are fixed or move with the gate (Body 1).
#pragma once

#include "engine/core/types.hpp"

#include <cstdint>

namespace wcmps::kernels {

/// The fields the predictor reads and writes (all of length n).
struct PredictorFields {
    Real* x;  ///< r^n [m]
    Real* y;
    Real* u;  ///< u^n [m/s] (walls: set to their prescribed velocity)
    Real* v;
    const std::int32_t* kind;
    const std::int32_t* body;  ///< 1: the gate
    const Real* nut;           ///< eddy viscosity nu_t [m^2/s]
    const Real* lap_u;         ///< <lap u> [1/(m s)]
    const Real* lap_v;
    const Real* dudx;  ///< [1/s]
    const Real* dvdy;
    const Real* ax_sps;  ///< 2 S.grad nu_t [m/s^2]
    const Real* ay_sps;
    const Real* ax_p;  ///< pressure acceleration of the last step [m/s^2]
    const Real* ay_p;
    const Real* av_x;  ///< acoustic-viscosity sum (used when PredictorParams::av_coef != 0)
    const Real* av_y;
    Real* xs;  ///< r* [m]
    Real* ys;
    Real* us;  ///< u* [m/s]
    Real* vs;
    Real* div;  ///< <div u> at r^n [1/s]
};

struct PredictorParams {
    Real nu = 0;       ///< laminar kinematic viscosity [m^2/s]
    Real g = 0;        ///< gravity, acting in -y [m/s^2]
    Real theta = 1;    ///< pressure implicitness: (1 - theta) of a_p^n enters u* [1]
    Real dt = 0;       ///< [s]
    Real gate_v = 0;   ///< vertical velocity of the gate [m/s]
    bool av = false;   ///< add the acoustic viscosity av_coef * av
    Real av_coef = 0;  ///< alpha l0 c0 2d/(lambda n0) [m/s]
};

/// u* = u^n + dt [g + (nu + nu_t) lap u + 2 S.grad nu_t + (1 - theta) a_p^n (+ AV)],
/// r* = r^n + dt u* for the fluid (method.md §1.6 step 2); walls and dummies get their
/// prescribed velocity. Returns the largest squared displacement |r* - r^n|^2 of a fluid
/// particle [m^2].
Real predict(Index n, const PredictorFields& f, const PredictorParams& p);

/// Corrector (method.md §1.6 step 5): a_p = -grad p / rho0 stored in (ax_p, ay_p), u^{n+1} =
/// u* + theta dt a_p, r^{n+1} = r^n + dt u^{n+1} for the fluid; walls and dummies move to r*.
/// Returns the largest |r^{n+1} - r^n|^2 [m^2]; shift2 receives the largest |r^{n+1} - r*|^2.
Real correct(Index n, Real* x, Real* y, Real* u, Real* v, const std::int32_t* kind, const Real* xs,
             const Real* ys, const Real* us, const Real* vs, Real* ax_p, Real* ay_p, Real rho0,
             Real theta, Real dt, Real& shift2);

/// u += du, r += dt du for the particles tg[0..nt) (the collision pass's targets).
void apply_velocity_change(Index nt, const Index* tg, Real* x, Real* y, Real* u, Real* v,
                           const Real* du, const Real* dv, Real dt);
/// u += du, r += dt du for every fluid particle.
void apply_velocity_change_fluid(Index n, const std::int32_t* kind, Real* x, Real* y, Real* u,
                                 Real* v, const Real* du, const Real* dv, Real dt);

/// The fields Fickian shifting reads and moves.
struct ShiftFields {
    Real* x;
    Real* y;
    Real* u;
    Real* v;
    Real* nc;         ///< continuity PND, carried along (nullptr: none)
    const Real* gnx;  ///< grad n at r* [1/m]
    const Real* gny;
    const Real* n;  ///< summation PND at r* [1]
    const Real* dudx;
    const Real* shear;
    const Real* dvdy;
    const std::int32_t* kind;
};

/// Fickian shifting (Lind et al. 2012, Skillen et al. 2013; method.md §4.3):
///   dr_i = -A l0 |u_i| dt grad(n)_i / n0,
/// along the surface only where n < 0.98 n0 (dr <- (I - s s^T) dr, s = grad n / |grad n|),
/// capped at 0.05 l0; u and the continuity PND are carried by their gradients (Xu et al. 2009).
void shift(Index n, const ShiftFields& f, Real coefficient, Real l0, Real n0, Real dt);

/// The continuity PND of the next step (method.md §4.2):
///   n^{n+1} = n^n + dt [ R + delta l0 c0 (2d/(lambda n0)) sum (n_j - n_i - n^H) w ]
/// with the rate R = rate[i] = sum w'(r) (r_j - r_i).(u*_j - u*_i) / r (the exact time derivative
/// of the summation at r*) and the diffusion sum diff[i]; coef = delta l0 c0 2d/(lambda n0)
/// [1/s]. A fluid particle whose summation PND n_sum is below n_surface (the free surface) is
/// reset to n0. With walls, wall-layer particles evolve by their own coefficient coef_walls;
/// other boundary particles get 0.
void continuity_update(Index n, const std::int32_t* kind, const Real* nc, const Real* rate,
                       const Real* diff, const Real* n_sum, Real coef, Real coef_walls,
                       Real n_surface, Real n0, bool walls, Real dt, Real* nc_next);

/// First-order consistent gradient (method.md §3.3): (ax, ay) <- (1/d) M^-1 (ax, ay) for the
/// fluid particles off the surface whose corrective matrix M = (mxx, mxy; mxy, myy) has
/// det M > det_min [1].
void apply_corrective_matrix(Index n, const std::int32_t* kind, const std::int32_t* surface,
                             const Real* mxx, const Real* mxy, const Real* myy, Real det_min,
                             Real* ax, Real* ay);

/// surface[i] = 1 for fluid and wall-layer particles with n[i] < n_surface, else 0.
void free_surface_flags(Index n, const std::int32_t* kind, const Real* nd, Real n_surface,
                        std::int32_t* surface);

/// max_i a[i] (0 for n = 0 or if every value is below 0).
Real max_value(Index n, const Real* a);
/// max over the fluid of a[i] (0 if none is above 0).
Real max_fluid_value(Index n, const std::int32_t* kind, const Real* a);
/// index_of_id[id[i]] = i (index_of_id sized max id + 1, filled with -1 by the caller).
void invert_ids(Index n, const std::int32_t* id, Index* index_of_id);

}  // namespace wcmps::kernels
