// SPDX-License-Identifier: MIT
/// \file
/// \brief Equation of state, neighbourhood minimum pressure and the pressure-gradient forms of
/// WC-MPS (method.md §1.2-§1.4).
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/options.hpp"
#include "engine/core/types.hpp"

#include <cstdint>

namespace wcmps::kernels {

/// Tait equation of state in number-density form (method.md §1.2, Monaghan's B = rho0 c0^2/gamma):
///   p_i = (rho0 c0^2 / gamma) [ (n*_i / n0)^gamma - 1 ]                   [Pa]
/// followed by the free-surface rule n*_i < beta n0 -> p_i = 0 (method.md §1.3) and, if
/// `clip_negative`, p_i = max(p_i, 0).
struct EosParams {
    Real rho0 = 1000;  ///< reference density [kg/m^3]
    Real c0 = 20;      ///< artificial sound speed [m/s]
    Real gamma = 7;    ///< Tait exponent [1]
    Real n0 = 1;       ///< lattice number density [1]
    Real beta = 0.97;  ///< free-surface threshold on n*/n0 [1]
    bool clip_negative = true;
    bool walls_continuity = false;  ///< wall-layer particles also take n_fluid (if given)

    Real stiffness() const { return rho0 * c0 * c0 / gamma; }  ///< B [Pa]
};

/// Scalar EOS (no free-surface rule, no clipping): exposed for tests and probes.
Real tait_pressure(Real n_over_n0, const EosParams& eos);

/// Pressure and free-surface flag of every particle from its number density.
/// Fluid and wall particles get EOS pressure; dummies get 0 (the caller gives them their wall
/// parent's, dummy_pressure_from_parent). If `n_fluid`
/// is given, fluid particles take their EOS density from it (the continuity PND), while the
/// free-surface rule still reads the summation `nd`.
void equation_of_state(Index n, const Real* nd, const std::int32_t* kind, const EosParams& eos,
                       Real* p, std::int32_t* surface, const Real* n_fluid = nullptr);

/// Bulk-viscous pressure (a linear von Neumann-Richtmyer / Landshoff artificial viscosity, added
/// to the EOS pressure; remedies.bulk_viscosity):
///   p_i <- max(p_i - rho0 zeta <div u>_i, p_min),   zeta = alpha l0 c0   [Pa]
/// for fluid particles that are not on the free surface (others keep p). It damps compression
/// and expansion (the acoustic modes that ring after an impact) but, unlike a pair-wise
/// Monaghan viscosity, has no shear part: a divergence-free flow (the spreading surge, a
/// rotation) feels nothing. `coef` = rho0 alpha l0 c0 [Pa s]; p_min = 0 with clipping.
void bulk_viscous_pressure(Index n, const std::int32_t* kind, const std::int32_t* surface,
                           const Real* div, Real coef, Real p_min, Real* p);

/// Dummy particles take the pressure of their parent wall-layer particle j, plus the
/// hydrostatic increment below it where the wall is wetted (method.md §1.7):
///   p_i = p_j + rho0 g (y_j - y_i)   if p_j > 0,   else 0                      [Pa]
/// `parent` holds original ids, `index_of_id` maps them to current indices.
void dummy_pressure_from_parent(Index n, const std::int32_t* kind, const std::int32_t* parent,
                                const Index* index_of_id, const Real* y, Real rho0_g, Real* p);

/// Hydrostatic-corrected Shepard smoothing of the pressure (method.md §4.2 (b), §4.5: pressure
/// diffusion), for fluid particles that are not free-surface particles and for wall-layer
/// particles, over their fluid and wall-layer neighbours (dummies excluded: they copy walls):
///   p_i <- p_i + kappa sum_j w_ij (p_j - p_i + rho0 g (y_j - y_i)) / sum_j w_ij
/// The hydrostatic term leaves p = rho0 g (H - y) unchanged; kappa = 1 replaces p by the
/// Shepard mean of the hydrostatically corrected neighbour pressures. Other particles keep p.
/// `kind`: the kinds as Real (kernels/kinds.hpp).
template <class Weight>
void pressure_smoothing(Index n, const Real* x, const Real* y, const Real* p, const Real* kind,
                        const std::int32_t* surface, const CellListView& cells, const Weight& w,
                        Real kappa, Real rho0_g, Real* p_out);

/// Wall pressure from the fluid (Adami, Hu & Adams 2012, eq. 27, for a wall at rest): for every
/// wall-layer particle (and every dummy too with `with_dummies`),
///   p_w = sum_f w_wf (p_f + rho0 g (y_f - y_w)) / sum_f w_wf   over its fluid neighbours f,
/// at least p_min, and 0 where it has none. Exact for a hydrostatic field. Other particles keep
/// p (p and p_out distinct). rho0_g = rho0 g [Pa/m]. The wall acceleration term of Adami et al.
/// is left out: the moving gate of Janosi 2004 lifts at a constant speed. Used by WC-MPS
/// (remedies.wall_pressure = "fluid", wall layer only: the dummies then take their parent's)
/// and by IISPH for its boundary particles (iisph::boundary_pressure).
/// `kind`: the kinds as Real (kernels/kinds.hpp).
template <class Weight>
void wall_pressure_from_fluid(Index n, const Real* x, const Real* y, const Real* p,
                              const Real* kind, const CellListView& cells, const Weight& w,
                              Real rho0_g, Real p_min, bool with_dummies, Real* p_out);

/// p-hat_i = min(p_i, min_{j: r_ij < re} p_j)  [Pa] (Koshizuka et al. 1998).
void neighbour_min(Index n, const Real* x, const Real* y, const Real* p, const CellListView& cells,
                   Real re, Real* p_min);

/// Optional extras of the gradient pass.
struct GradientExtras {
    Real* p_min_out = nullptr;          ///< p-hat_i [Pa] (computed in the pass for MinI, CmpsI)
    std::int32_t* near_flag = nullptr;  ///< 1 if a collision may concern i (see below), else 0
    /// PndWeighted only, and required by it: n Real of scratch. The pass fills it with p / n
    /// first, so that the pair loop needs no second division (bit-identical to dividing there).
    Real* p_over_n = nullptr;  ///< [Pa]
    Real near = 0;             ///< flag pairs closer than this [m]
    /// Single: the pair arithmetic in float (CubicWeight only; kernels/detail/simd16.hpp).
    Precision precision = Precision::Double;
};

/// True for the forms that need p-hat of the neighbours (Cmps): neighbour_min must run first.
/// The others compute what they need in the gradient pass itself.
bool needs_separate_pmin(GradientForm form);

/// Pressure gradient for the targets of kind Fluid; other targets get 0. All particles act as
/// sources j. `coef` = d / n0 [1]. `p_min` (from neighbour_min) is read by Cmps only, nd by
/// PndWeighted.
template <class Weight>
void pressure_gradient(GradientForm form, Index n, const Real* x, const Real* y, const Real* p,
                       const Real* p_min, const Real* nd, const std::int32_t* kind,
                       const CellListView& cells, const Weight& w, Real coef, Real* gx, Real* gy,
                       const GradientExtras& extras = {});

}  // namespace wcmps::kernels
