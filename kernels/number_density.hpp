// SPDX-License-Identifier: MIT
/// \file
/// \brief Particle number density, method.md §0 and §1.2.
///
///   n_i = sum_{j != i, r_ij < re} w(r_ij)                                 [dimensionless]
///
/// Gather form: each i writes only n_out[i], so the result is independent of the thread count.
/// Every particle (fluid, wall, dummy) is both a target i and a source j.
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/options.hpp"
#include "engine/core/types.hpp"

namespace wcmps::kernels {

struct CubicWeight;

template <class Weight>
void number_density(Index n, const Real* x, const Real* y, const CellListView& cells,
                    const Weight& w, Real* n_out);

/// number_density in single precision (solver.precision = "single", method.md §1.9): the same
/// sum from float copies of the positions, two candidate blocks per 16-lane vector; n_out
/// double.
void number_density_single(Index n, const Real* x, const Real* y, const CellListView& cells,
                           const CubicWeight& w, Real* n_out);

/// Same sum restricted to targets of kind `target_kind` (others get n_out = 0 unless
/// `others` is given, whose value is copied). Used to refresh only the fluid part.
template <class Weight>
void number_density_of_kind(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            std::int32_t target_kind, const CellListView& cells, const Weight& w,
                            Real* n_out);

/// Outputs of number_density_moments for fluid targets (0 for the others).
struct DensityMoments {
    Real* gnx;  ///< grad n_i = sum_j w'(r_ij) (r_i - r_j) / r_ij: points up the density  [1/m]
    Real* gny;
    Real* mxx;  ///< M_i = (1/n0) sum_j w_ij (r_j - r_i)(r_j - r_i)^T / r_ij^2: I/d on a lattice
    Real* mxy;
    Real* myy;
    Real inv_n0;  ///< 1 / n0
    /// Optional (with `rate`): the exact time derivative of the summation PND for the
    /// velocities u, v (walls enter with theirs), the rate of the continuity PND:
    ///   dn_i/dt = sum_j w'(r_ij) (r_j - r_i).(u_j - u_i) / r_ij                  [1/s]
    /// A continuity PND advanced with it stays equal to the summation of the particles it
    /// moves, up to the time error (and whatever else is added), also in a disordered clump.
    /// (The corrected MPS divergence -n div u in its place drifted from the positions:
    /// docs/notebook/2026-12-18-removed-options.md.)
    const Real* u = nullptr;
    const Real* v = nullptr;
    Real* rate = nullptr;
    /// Single: the fluid targets' pair arithmetic in float (CubicWeight only;
    /// kernels/detail/simd16.hpp, method.md §1.9). The other targets' n stays double.
    Precision precision = Precision::Double;
};

/// Number density of every particle and, for fluid targets, the density gradient (particle
/// shifting, method.md §4.3) and the moment matrix whose inverse is the corrective matrix of the
/// first-order consistent gradient (method.md §3.3), in one pass.
template <class Weight>
void number_density_moments(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            const CellListView& cells, const Weight& w, Real* n_out,
                            const DensityMoments& out);

/// Continuity PND of the wall-layer particles (remedies.pnd_walls): for targets of kind Wall,
///   rate_i = sum_j w'(r_ij) (r_j - r_i).(u_j - u_i) / r_ij   (every neighbour)        [1/s]
///   diff_i = sum_{j fluid or wall} (nc_j - nc_i + hydro_coef (y_j - y_i)) w_ij        [1]
/// (the exact rate of the summation, and the hydrostatic-corrected diffusion sum of the fluid's
/// delta-MPS). With `lgx`, `lgy` (the renormalised gradient of nc, renormalised_gradient) the
/// pair term is instead nc_j - nc_i - (L_i + L_j).(r_j - r_i) / 2 (Antuono et al. 2010).
/// Other entries are left alone.
/// `kind`: the kinds as Real (kernels/kinds.hpp).
template <class Weight>
void wall_pnd_rate_and_diffusion(Index n, const Real* x, const Real* y, const Real* u,
                                 const Real* v, const Real* kind, const Real* nc,
                                 const CellListView& cells, const Weight& w, Real hydro_coef,
                                 const Real* lgx, const Real* lgy, Real* rate, Real* diff);

/// Renormalised gradient of a scalar field f (the continuity PND), for the corrected PND
/// diffusion of Antuono et al. 2010 (method.md §4.1):
///   L_i = M_i^-1 sum_j (f_j - f_i)(r_j - r_i) w_ij / r_ij^2,
///   M_i = sum_j (r_j - r_i)(r_j - r_i)^T w_ij / r_ij^2                              [f/m]
/// over targets and neighbours whose kind (as a Real, kernels/kinds.hpp) is <= `max_kind`
/// (fluid only, or fluid and wall layer). L is exact for a linear field whatever the support
/// (cut at the free surface, disordered particles). Where M_i / n0 is ill conditioned (det
/// below 0.05 (tr/2)^2, nearly collinear neighbours) or nearly empty (tr/2 < 0.025; a full
/// lattice support gives I/d, tr/2 = 0.5) the plain MPS gradient (d/n0) sum ... is used.
/// Other targets get 0.
template <class Weight>
void renormalised_gradient(Index n, const Real* x, const Real* y, const Real* kind, const Real* f,
                           const CellListView& cells, const Weight& w, Real max_kind, Real n0,
                           Real* gx, Real* gy);

}  // namespace wcmps::kernels
