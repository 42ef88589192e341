// SPDX-License-Identifier: MIT
/// \file
/// \brief Velocity derivatives for the predictor: viscous Laplacian, velocity gradient (for the
/// SPS strain rate and the divergence diagnostic), and the SPS turbulence terms.
/// method.md §0, §1.5 and §2.
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/options.hpp"
#include "engine/core/types.hpp"

#include <cstdint>

namespace wcmps::kernels {

/// Outputs of one pass over the neighbours of each fluid particle.
struct VelocityDerivatives {
    Real* lap_u;  ///< <lap u>_i = (2d/(lambda n0)) sum_j (u_j - u_i) w_ij     [1/(m s)]
    Real* lap_v;
    Real* dudx;   ///< <grad u>_i = (d/n0) sum_j (u_j - u_i)(r_j - r_i)/r_ij^2 w_ij   [1/s]
    Real* shear;  ///< du/dy + dv/dx = 2 S_xy (the only use of the off-diagonal terms)  [1/s]
    Real* dvdy;
    /// Optional: the MPS gradient of a scalar (the eddy viscosity of the previous step) in the
    /// same pass, <grad nu_t>_i = (d/n0) sum_j (nu_j - nu_i)(r_j - r_i)/r_ij^2 w_ij  [m/s].
    /// Only fluid neighbours enter it: nu_t is not defined on the walls. Their stored 0 made the
    /// gradient point away from the wall, and 2 S.grad(nu_t) then pushed a particle sliding over
    /// the bed along its shear, with a force that grows as u nu_t ~ u^2 (method.md §2; an IISPH run
    /// of LaRocque at l0 = 0.02 m blew up that way, and WC-MPS gained energy from it at the bed).
    const Real* nut = nullptr;
    Real* gx_nut = nullptr;
    Real* gy_nut = nullptr;
    /// Optional: the hydrostatic-corrected Laplacian sum of the continuity number density over
    /// fluid neighbours (the delta-MPS diffusion, method.md §4.1-4.2), without its coefficient:
    ///   sum_{j fluid} (n_j - n_i - hydro_coef (y_i - y_j)) w_ij
    /// hydro_coef = n0 g / c0^2 [1/m] is the hydrostatic PND gradient of the linearised EOS.
    const Real* nc = nullptr;
    Real* diffusion = nullptr;
    Real hydro_coef = 0;
    /// The diffusion sum also over wall-layer neighbours (their continuity PND evolves too,
    /// remedies.pnd_walls): the pair term is then the same, with opposite signs, in the fluid's
    /// and the wall's sum (wall_pnd_rate_and_diffusion), so the exchange conserves n.
    bool diffusion_walls = false;
    /// Optional (with nc): the renormalised gradient L of nc (renormalised_gradient,
    /// number_density.hpp). The pair term of the diffusion sum is then
    ///   nc_j - nc_i - (L_i + L_j).(r_j - r_i) / 2
    /// (Antuono et al. 2010, method.md §4.1) in place of the hydrostatic correction: it
    /// vanishes for every linear field, so the diffusion acts on the noise and not on the
    /// smooth (hydrostatic and dynamic) part of the pressure.
    const Real* diffusion_gx = nullptr;
    const Real* diffusion_gy = nullptr;
    /// Optional: the pair-normal velocity Laplacian of an artificial (acoustic) viscosity,
    ///   sum_j ((u_j - u_i).(r_j - r_i) / r_ij^2) (r_j - r_i) w_ij        [m/s]
    /// over fluid neighbours (Monaghan-type: damps compression, not rotation; walls excluded so
    /// that the wall pressure still stops water). With av_compressive_only (Monaghan 1992's
    /// switch) only approaching pairs, (u_j - u_i).(r_j - r_i) < 0, contribute: a spreading
    /// surge is not slowed down.
    Real* av_x = nullptr;
    Real* av_y = nullptr;
    bool av_compressive_only = true;
    /// The kinds as Real (kernels/kinds.hpp), required with nut, the diffusion and the acoustic
    /// viscosity, which read the neighbours' kind.
    const Real* kind_real = nullptr;
    /// Single: the pair arithmetic in float (CubicWeight only; kernels/detail/simd16.hpp,
    /// method.md §1.9).
    Precision precision = Precision::Double;
};

/// One neighbour pass computing the Laplacian and the gradient of velocity for fluid targets
/// (others get 0). Walls and dummies enter with their stored velocity (0 for a fixed wall:
/// no-slip, method.md §1.5). lap_coef = 2d/(lambda n0) [1/m^2], grad_coef = d/n0 [1].
template <class Weight>
void velocity_derivatives(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                          const std::int32_t* kind, const CellListView& cells, const Weight& w,
                          Real lap_coef, Real grad_coef, const VelocityDerivatives& out);

/// Smagorinsky eddy viscosity of the SPS model (Gotoh et al. 2001, method.md §2):
///   nu_t = (Cs l0)^2 |S|,  |S| = sqrt(2 S_ab S_ab),  S_ab = (du_a/dx_b + du_b/dx_a)/2   [m^2/s]
/// `shear` = du/dy + dv/dx.
void sps_eddy_viscosity(Index n, const std::int32_t* kind, const Real* dudx, const Real* shear,
                        const Real* dvdy, Real cs, Real l0, Real* nu_t);

/// SPS acceleration beyond nu_t lap u (method.md §2): a_a = 2 S_ab (d nu_t / dx_b)   [m/s^2]
void sps_acceleration(Index n, const std::int32_t* kind, const Real* dudx, const Real* shear,
                      const Real* dvdy, const Real* gx_nut, const Real* gy_nut, Real* ax, Real* ay);

/// MPS gradient of a scalar field (method.md §0):
///   <grad phi>_i = (d/n0) sum_j (phi_j - phi_i)(r_j - r_i)/r_ij^2 w_ij
/// for targets of kind Fluid if `kind` is given, else for all. `coef` = d/n0.
template <class Weight>
void scalar_gradient(Index n, const Real* x, const Real* y, const Real* phi,
                     const std::int32_t* kind, const CellListView& cells, const Weight& w,
                     Real coef, Real* gx, Real* gy);

/// MPS Laplacian of a scalar field (method.md §0):
///   <lap phi>_i = (2d/(lambda n0)) sum_j (phi_j - phi_i) w_ij.  `coef` = 2d/(lambda n0).
template <class Weight>
void scalar_laplacian(Index n, const Real* x, const Real* y, const Real* phi,
                      const std::int32_t* kind, const CellListView& cells, const Weight& w,
                      Real coef, Real* lap);

/// MPS divergence of a vector field (method.md §0):
///   <div u>_i = (d/n0) sum_j (u_j - u_i).(r_j - r_i)/r_ij^2 w_ij.  `coef` = d/n0.
template <class Weight>
void divergence(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                const std::int32_t* kind, const CellListView& cells, const Weight& w, Real coef,
                Real* div);

}  // namespace wcmps::kernels
