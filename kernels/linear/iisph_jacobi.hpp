// SPDX-License-Identifier: MIT
/// \file
/// \brief The pressure solve of IISPH (method.md §5 steps 6 and 8): relaxed Jacobi iterations on
/// the system a_ii p_i + sum_j (...) = rho0 - rho_adv_i that the kernels of kernels/iisph.hpp
/// set up. With the conjugate-gradient solver of implicit MPS (ppe_cg.hpp) the linear solvers
/// of the engine are in this folder. Conventions (kinds as Real, gather form, cell size >= 2h)
/// are those of kernels/iisph.hpp.
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/types.hpp"
#include "kernels/iisph.hpp"

#include <functional>

namespace wcmps::kernels::iisph {

/// The particles of a pass (arrays of n entries): positions [m], kinds as Real, boundary
/// volumes V_b [m^2] (0 for fluid) and SPH densities [kg/m^3].
struct Particles {
    Index n = 0;
    const Real* x = nullptr;
    const Real* y = nullptr;
    const Real* kind = nullptr;
    const Real* vb = nullptr;
    const Real* rho = nullptr;
};

/// The per-particle terms of the pressure system (advection_terms, a_ii): d_ii [s^2 m^2/kg],
/// the advected density rho_adv [kg/m^3] and a_ii [s^2/m^2].
struct PressureSystem {
    const Real* dii_x = nullptr;
    const Real* dii_y = nullptr;
    const Real* rho_adv = nullptr;
    const Real* aii = nullptr;
};

/// Scratch arrays of the Jacobi iteration (n entries each, caller-owned, any content on entry).
struct JacobiScratch {
    Real* sx;   ///< S_i = sum_j d_ij p_j, x component [m] (step 8, first pass)
    Real* sy;   ///< y component [m]
    Real* err;  ///< predicted density error rho_i^{l+1} - rho0 of fluid i (or its absolute
                ///< value, Params::absolute_error) [kg/m^3]; 0 elsewhere
};

/// One relaxed Jacobi iteration, method.md §5 step 8, in two neighbour passes:
///   pass 1: S_i = sum_j d_ij p_j^l = -dt^2 sum_{j fluid} (m/rho_j^2) p_j^l grad W_ij
///   pass 2: sigma_i = sum_{j fluid} m (S_i - d_jj p_j^l - (S_j - d_ji p_i^l)).grad W_ij
///                     + sum_b Psi_b S_i.grad W_ib,
///           p_i^{l+1} = max(0, (1 - omega) p_i^l + omega/a_ii (rho0 - rho_adv_i - sigma_i)),
///           p^{l+1} = 0 where |a_ii| <= kTinyAii dt^2/h^2,
///           err_i = rho_adv_i + a_ii p_i^{l+1} + sigma_i - rho0 (all fluid i), or its absolute
///           value with Params::absolute_error.
/// Reads p_in, writes p_out (distinct arrays: a pure Jacobi sweep). Boundary entries of p_in
/// are ignored (the boundary mirrors p_i) and those of p_out are set to 0.
/// Returns the average of err_i / rho0 (or |err_i| / rho0) over the fluid particles with
/// p_i^{l+1} > 0 (0 if none),
/// summed in a fixed order.
Real jacobi_iteration(const Particles& pt, const PressureSystem& sys, const Real* p_in,
                      const CellListView& cells, const CubicSpline2D& w, const Params& prm,
                      const JacobiScratch& scratch, Real* p_out);

/// Stopping rule of the iteration (method.md §5 step 8 and the parameter table).
struct SolveControl {
    Real eta = 1e-3;   ///< tolerated average density error, as a fraction of rho0 [1]
    int min_iter = 2;  ///< at least this many iterations
    int max_iter = 100;
    /// Warm start p^0 = warm_start p(t - dt), in [0, 1] (method.md §5 step 6: 0.5).
    Real warm_start = 0.5;
    /// Called after every iteration, outside the parallel regions (may throw: the caller's
    /// stop request; the kernels know nothing of it).
    std::function<void()> between_iterations;
};

struct SolveStats {
    int iterations = 0;          ///< Jacobi iterations done
    Real avg_density_error = 0;  ///< of the last iteration, as a fraction of rho0 [1]
    bool converged = false;      ///< avg_density_error <= eta after >= min_iter iterations
};

/// Pressure solve, method.md §5 steps 6 and 8: warm start p^0 = 0.5 p(t - dt) (step 6), then
/// relaxed Jacobi iterations until avg error <= eta with l >= min_iter, or l = max_iter.
/// p: on entry the pressure of the previous step p(t - dt) (fluid entries; boundary entries are
/// ignored), on return the solution [Pa] (0 at boundary entries). p_tmp: one more scratch array
/// of n entries (the other Jacobi buffer).
SolveStats solve_pressure(const Particles& pt, const PressureSystem& sys, const CellListView& cells,
                          const CubicSpline2D& w, const Params& prm, const SolveControl& ctl,
                          const JacobiScratch& scratch, Real* p_tmp, Real* p);

}  // namespace wcmps::kernels::iisph
