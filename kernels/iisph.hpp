// SPDX-License-Identifier: MIT
/// \file
/// \brief Implicit incompressible SPH (IISPH; Ihmsen, Cornelis, Solenthaler, Horvath & Teschner
/// 2014) in 2-D with Akinci et al. (2012) boundary particles: method.md §5.
///
/// A standalone kernel module: it does not depend on the MPS weights or the MPS step. Units
/// (2-D, per unit depth): W [1/m^2], grad W [1/m^3], fluid mass m and boundary pseudo-mass
/// Psi_b = rho0 V_b [kg/m], boundary volume V_b [m^2], density [kg/m^3], pressure [Pa],
/// d_ii [s^2 m^2/kg] (d_ii p is a displacement [m]), a_ii [s^2/m^2] (a_ii p is a density).
///
/// Order of the calls in one time step (method.md §5 step numbers):
///   boundary_volume   once for fixed walls (again whenever boundary particles move)
///   density           step 1                                       1 neighbour pass
///   advection_terms   steps 3-5 (d_ii, rho_adv from v_adv)           1 neighbour pass
///   a_ii              step 7                                       1 neighbour pass
///   solve_pressure    steps 6 and 8 (relaxed Jacobi, kernels/linear/iisph_jacobi.hpp)
///                                                                2 neighbour passes / iteration
///   pressure_acceleration  step 9                                  1 neighbour pass
/// Step 10 (symplectic Euler) is the caller's.
///
/// Conventions shared by every function:
/// - Kinds (engine/types.hpp): kFluid particles are the unknowns; every other kind (wall and
///   dummy alike) is an Akinci boundary particle. Outputs of boundary entries are written too
///   (0, or rho0 for the density) so that no entry is left undefined. `kind` is the kinds as
///   Real numbers (kernels/kinds.hpp; RealField::KindR in the engine): an int32 kind in a block
///   loop halves its vector width (the Jacobi sweep took 66 ms against 37.7 ms at 10^5).
/// - Gather form with fixed-order per-lane sums: every i writes only its own outputs, so all
///   results are bitwise independent of the number of threads.
/// - Precondition: the cell list was built with a cell size >= the kernel support 2h (the 3 x 3
///   stencil then holds every neighbour within 2h). `CellListView` does not carry the cell size,
///   so `Params::cell_size` must be set to it (e.g. `CellGrid::cell_size()`): every entry point
///   throws std::invalid_argument if it is smaller than 2h, or if a parameter is out of range.
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/types.hpp"
#include "kernels/weight.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

namespace wcmps::kernels::iisph {

/// Fluid particle mass [kg/m] that gives rho = rho0 exactly to an interior particle of a square
/// lattice of spacing l0: m = rho0 / sum_j W(|r_ij|) over the lattice, self included
/// (method.md §5, "calibrate m"). For h = l0, sum_j W l0^2 = 1.000862 and m = 0.999139 rho0 l0^2.
inline Real calibrated_mass(Real h, Real l0, Real rho0) {
    const CubicSpline2D w(h);
    const int m = static_cast<int>(std::ceil(w.support / l0)) + 1;
    Real s = 0;
    for (int a = -m; a <= m; ++a)
        for (int b = -m; b <= m; ++b) {
            const Real dx = a * l0, dy = b * l0;
            s += w.masked(dx * dx + dy * dy);
        }
    return rho0 / s;
}

/// Scalar parameters of the solver. Every entry point validates the ones it uses.
struct Params {
    Real rho0 = 1000;    ///< rest density [kg/m^3]
    Real mass = 0;       ///< fluid particle mass per unit depth [kg/m] (e.g. calibrated_mass)
    Real dt = 0;         ///< time step [s]
    Real omega = 0.5;    ///< relaxation of the Jacobi iteration, in (0, 1] [1]
    Real cell_size = 0;  ///< cell size of the cell list [m]; must be >= the support 2h
    /// k_b of the boundary pressure force -k_b Psi_b (p_i/rho_i^2) grad W_ib (and of its d_ii
    /// part) [1]. 1: Akinci et al. (2012), whose one-layer V_b is about twice a fluid particle's
    /// volume. 2: the symmetric form with the mirrored pressure, Psi_b (p_i/rho_i^2 +
    /// p_b/rho_i^2) with p_b = p_i, for boundary particles of a fluid particle's volume (lattice
    /// walls, V_b = m/rho0): with k_b = 1 there, uniform pressure would push the first fluid
    /// row into the wall, since sum_b grad W_ib = -sum_j grad W_ij on a full lattice.
    Real boundary_force_factor = 1;
    /// Stop measure of the Jacobi iteration: true, the mean of |err_i| over the particles with
    /// p > 0; false, the signed mean of err_i (Ihmsen et al. 2014). With the signed mean the
    /// expanding particles next to the surface (p > 0, err < 0) cancel the compressed rows over
    /// the floor: in a still tank (docs/notebook/2026-12-13-comparators.md) the test passed after 2
    /// iterations with the bottom pressure at 5-25 % of hydrostatic, and the tank sloshed at up
    /// to 2.6 m/s.
    bool absolute_error = true;
};

/// Boundary volumes of Akinci et al. (2012), method.md §5 "Boundary":
///   V_b = 1 / sum_{k boundary} W_bk   (k = b included)                       [m^2]
/// for every particle of kind != kFluid; vb[i] = 0 for fluid particles. Only the boundary
/// neighbours count: fluid particles never change V_b.
void boundary_volume(Index n, const Real* x, const Real* y, const Real* kind,
                     const CellListView& cells, const CubicSpline2D& w, const Params& prm,
                     Real* vb);

/// Density, method.md §5 step 1 (Psi_b = rho0 V_b):
///   rho_i = sum_{j fluid} m W_ij (j = i included) + sum_{b boundary} rho0 V_b W_ib  [kg/m^3]
/// for fluid i; rho[i] = rho0 for boundary particles (not used by the solver; it keeps
/// p/rho^2 finite should anyone form it).
void density(Index n, const Real* x, const Real* y, const Real* kind, const Real* vb,
             const CellListView& cells, const CubicSpline2D& w, const Params& prm, Real* rho);

/// Advection terms, method.md §5 steps 4 and 5, for fluid i (boundary entries get 0):
///   d_ii     = -dt^2 sum_j (m/rho_i^2) grad W_ij - dt^2 sum_b (Psi_b/rho_i^2) grad W_ib
///   rho_adv_i = rho_i + dt sum_j m (v_i - v_j).grad W_ij + dt sum_b Psi_b (v_i - v_b).grad W_ib
/// u, v hold the predicted velocity v_adv (step 3) for fluid entries and the boundary velocity
/// v_b [m/s] for boundary entries (0 for a fixed wall). rho from `density`.
void advection_terms(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                     const Real* kind, const Real* vb, const Real* rho, const CellListView& cells,
                     const CubicSpline2D& w, const Params& prm, Real* dii_x, Real* dii_y,
                     Real* rho_adv);

/// Diagonal of the IISPH system, method.md §5 step 7 (PySPH boundary form), for fluid i
/// (boundary entries get 0):
///   a_ii = sum_j m (d_ii - d_ji).grad W_ij + sum_b Psi_b d_ii.grad W_ib,
///   d_ji = dt^2 (m/rho_i^2) grad W_ij.                                          [s^2/m^2]
/// a_ii < 0 for every fluid particle with a neighbour; 0 for an isolated one.
void a_ii(Index n, const Real* x, const Real* y, const Real* kind, const Real* vb, const Real* rho,
          const Real* dii_x, const Real* dii_y, const CellListView& cells, const CubicSpline2D& w,
          const Params& prm, Real* aii);

/// |a_ii| at or below this is "tiny" (method.md §5 step 8): p = 0. Scaled with dt^2/h^2, the
/// size of a_ii: at h = l0 an interior lattice particle has a_ii = -0.519 dt^2/h^2, one next to
/// a 3-layer wall -0.36, one in the free-surface row -0.89.
inline constexpr Real kTinyAii = 1e-9;  ///< in units of dt^2 / h^2

/// Pressure acceleration, method.md §5 step 9 (the boundary mirrors p_i), for fluid i
/// (boundary entries get 0):
///   a_i^p = -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij - sum_b Psi_b (p_i/rho_i^2) grad W_ib
/// [m/s^2]. Boundary entries of p are ignored.
void pressure_acceleration(Index n, const Real* x, const Real* y, const Real* kind, const Real* vb,
                           const Real* rho, const Real* p, const CellListView& cells,
                           const CubicSpline2D& w, const Params& prm, Real* ax, Real* ay);

/// Hydrostatic part of the boundary pressure force for the mirrored form (Params::
/// boundary_force_factor = 2), for fluid i (boundary entries get 0):
///   a_i^h = -sum_b Psi_b (rho0 g (y_i - y_b) / rho_i^2) grad W_ib              [m/s^2]
/// It makes the mirrored boundary pressure p_b = p_i + rho0 g (y_i - y_b) (the static part of
/// Adami, Hu & Adams 2012) instead of p_i. It does not depend on the unknown pressure, so it
/// belongs to the non-pressure acceleration (method.md §5 step 2). Without it the first fluid
/// row over a floor lacks rho0 g l0 of support and the column sinks into its bottom rows.
void boundary_hydrostatic_acceleration(Index n, const Real* x, const Real* y, const Real* kind,
                                       const Real* vb, const Real* rho, const CellListView& cells,
                                       const CubicSpline2D& w, const Params& prm, Real g, Real* ax,
                                       Real* ay);

/// XSPH viscosity (Schechter & Bridson 2012; the default viscosity of SPlisHSPlasH's IISPH
/// scenes), a non-pressure term of method.md §5 step 2, as the velocity change of one step:
///   du_i = -c sum_{j fluid} (m / rho_j) (u_i - u_j) W_ij                              [m/s]
/// for fluid i (boundary entries 0); c [1] is the XSPH coefficient. It conserves momentum
/// (pairwise antisymmetric up to rho_i/rho_j) and damps the velocity noise between
/// neighbours that the density constraint alone leaves undamped.
void xsph_velocity_change(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                          const Real* kind, const Real* rho, const CellListView& cells,
                          const CubicSpline2D& w, const Params& prm, Real c, Real* du, Real* dv);

/// Pressure of the boundary particles, for the wall probes and the output only (the solver
/// mirrors p_i at the boundary, method.md §5 step 9): the Shepard average of the fluid
/// neighbours' pressure carried hydrostatically to the boundary particle (the static part of
/// Adami, Hu & Adams 2012):
///   p_b = sum_f W_bf (p_f + rho0 g (y_f - y_b)) / sum_f W_bf,  clipped at 0,      [Pa]
/// and 0 with no fluid neighbour. g [m/s^2] acts in -y. Reads p (fluid entries), writes
/// p_out: p_b for the boundary entries, a copy of p for the fluid ones (distinct arrays).
void boundary_pressure(Index n, const Real* x, const Real* y, const Real* kind,
                       const CellListView& cells, const CubicSpline2D& w, const Params& prm, Real g,
                       const Real* p, Real* p_out);

/// Number density and free-surface flag from the SPH density, so that the checks, the snapshots
/// and the statistics read the same fields for every method: n = n0 rho / rho0 for the fluid
/// (n0 elsewhere), surface where rho < beta rho0.
void density_to_fields(Index n, const std::int32_t* kind, const Real* rho, Real rho0, Real n0,
                       Real beta, Real* nd, std::int32_t* surf);

/// (u, v) += f (ax, ay) on the fluid: a non-pressure term added to the advected velocity.
void add_to_fluid_velocity(Index n, const std::int32_t* kind, const Real* ax, const Real* ay,
                           Real f, Real* u, Real* v);

/// Symplectic Euler (method.md §5 step 10): u = v_adv + dt a_p, r += dt u for the fluid;
/// boundary particles move to their prescribed r*.
void symplectic_euler(Index n, const std::int32_t* kind, Real* x, Real* y, Real* u, Real* v,
                      const Real* xs, const Real* ys, const Real* us, const Real* vs,
                      const Real* axp, const Real* ayp, Real dt);

}  // namespace wcmps::kernels::iisph
