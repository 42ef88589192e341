// SPDX-License-Identifier: MIT
/// \file
/// \brief Assembly of the pressure Poisson equation (PPE) of standard implicit MPS (Koshizuka &
/// Oka 1996) and its improved sources (method.md §3), in 2-D, over SoA arrays and a cell list.
///
/// The PPE of particle i (method.md §3.1 item 3, §3.2):
///   <lap p>_i - (alpha rho0 / dt^2) p_i = b_i                                        [Pa/m^2]
/// with the Laplacian <lap p>_i = sum_j c(r_ij) (p_j - p_i). The system is A p = b with
///   A_ij = c(r_ij)                         for every neighbour j that is an unknown,
///   A_ii = -sum_j c(r_ij) - alpha rho0/dt^2, summed over ALL fluid and wall-layer neighbours,
///                                          including the free-surface ones (p = 0: they drop
///                                          out of the system, method.md §3.2),
/// and what is stored is the symmetric positive definite form  (-A) p = -b.
///
/// Which particles take part (method.md §3.2, last bullet: "include the wall layer as unknowns
/// and the dummy layers only in n"):
///   - unknowns: fluid and wall-layer particles whose surface flag is 0;
///   - free-surface particles (flag 1, fluid or wall: the caller decides, n*_i < beta n0):
///     Dirichlet p = 0, not in the system, but they enter the diagonal of their neighbours;
///   - dummies: not unknowns and not in the Laplacian sums at all; they enter only the number
///     density n* given by the caller, and the velocity sums of the Mixed / HS sources (which
///     differentiate n* or the velocity field over the same particles as n*).
///
/// Rows are the unknowns in particle order (`row_of`, `particle_of_row`), so the column
/// indices of a row come out ascending from the ascending stencil ranges. The rows are built
/// in an OpenMP gather loop (each thread fills its own contiguous block of rows) and the
/// blocks are concatenated in row order: the matrix is bitwise identical for any thread count.
///
/// Unlike the other kernels this one allocates (the matrix); `System` keeps the per-thread
/// buffers, so that a `System` reused from step to step reallocates only when it grows.
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/types.hpp"
#include "kernels/weight.hpp"

// GCC 12 reports false -Wmaybe-uninitialized positives in its AVX-512 intrinsics (the
// self-initialised _mm256_undefined_pd, GCC bug 105593, fixed in 13) wherever Eigen reduces a
// vector (norm, dot) with -march=native; the warning follows the intrinsics header's location,
// so it is silenced for these headers only. This must be the first inclusion of Eigen (and of
// immintrin.h) in a translation unit to take effect.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#include <Eigen/SparseCore>
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic pop
#endif

#include <cmath>
#include <cstdint>
#include <vector>

namespace wcmps::kernels::ppe {

/// The stored matrix -A: compressed row-major (CSR), so that Eigen's sparse matrix-vector
/// product (and thereby ConjugateGradient with Lower|Upper and BiCGSTAB) runs on all threads,
/// and so that rows can be written block by block. Column indices ascend within each row.
using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, Index>;
using Vector = Eigen::VectorXd;

/// Laplacian model, method.md §0 and §3.3.
enum class Laplacian {
    /// Koshizuka & Oka (1996): c(r) = 2d/(lambda n0) w(r), with the lattice lambda and n0 of
    /// the Laplacian weight (method.md §0). Exact for quadratic fields on a square lattice.
    Standard,
    /// Khayyer & Gotoh (2010), the divergence of the gradient model: c(r) = (1/n0)
    /// (w''(r) - w'(r)/r), i.e. (1/n0) 3 re / r^3 for w = re/r - 1 (method.md §3.3; the form of
    /// the paper). For the cubic weight the same expression gives (1/n0) [6 (1 - r/re)/re^2
    /// + 3 (1 - r/re)^2 / (re r)].
    HL,
};

/// Source term b_i, method.md §3.1 and §3.3 (alpha_i = (n*_i - n0)/n0):
enum class Source {
    /// b_i = -(rho0/dt^2) alpha_i                                        (method.md §3.1, item 3)
    Pnd,
    /// Tanaka & Masunaga 2010 / Kondo & Koshizuka 2011:
    /// b_i = (rho0/dt) <div u*>_i - gamma_r (rho0/dt^2) alpha_i, with the MPS divergence
    /// <div u*>_i = (d/n0) sum_j (u*_j - u*_i).r_ij / r_ij^2 w_ij         (method.md §0, §3.3)
    Mixed,
    /// Khayyer & Gotoh 2009: b_i = -(rho0/(n0 dt)) Dn*_i/Dt, with the analytic time derivative
    /// of the number density Dn_i/Dt = sum_j w'(r_ij)/r_ij r_ij.u_ij, r_ij = r_j - r_i,
    /// u_ij = u*_j - u*_i; for w = re/r - 1 this is b_i = (rho0/(n0 dt)) sum_j (re/r_ij^3)
    /// r_ij.u_ij as written in method.md §3.3.
    HS,
    /// HS plus the error-compensating source of Khayyer & Gotoh 2011 (method.md §3.3), with
    /// beta_i = (dt/n0) Dn*_i/Dt:
    ///   b_i = -(rho0/dt^2) beta_i - (rho0/dt^2) ( |alpha_i| beta_i + |beta_i| alpha_i ).
    /// The magnitude and grouping are those of method.md, ECS = (rho0/dt)[|alpha| beta/dt +
    /// |beta| alpha/dt], which method.md flags as to be checked against the paper. The sign is
    /// chosen so that ECS acts in the direction of the HS and PND sources (compression ->
    /// more pressure), as in VoxarMPS `sourceCalc` (there in the -b convention, ECS added to
    /// +beta/dt^2); read literally with method.md's own HS sign, the ECS line would oppose them.
    HS_ECS,
};

/// Parameters of the assembly.
struct Params {
    Laplacian laplacian = Laplacian::Standard;
    Source source = Source::Pnd;
    Real rho0 = 1000;     ///< reference density [kg/m^3]
    Real dt = 0;          ///< time step [s]
    Real n0 = 0;          ///< lattice number density of the density weight (sources) [1]
    Real n0_lap = 0;      ///< lattice number density of the Laplacian weight [1]
    Real lambda_lap = 0;  ///< lattice lambda of the Laplacian weight (Standard) [m^2]
    Real gamma_r = 0.01;  ///< relaxation of the PND part of the Mixed source [1]
    /// Weak compressibility (Ikeda et al. 2001, method.md §3.2): alpha rho0/dt^2 is subtracted
    /// from A_ii. alpha is an artificial compressibility [1/Pa]; method.md cites 1e-6 to 1e-7
    /// (PolyMPS 1e-6, VoxarMPS 1e-7). 0 switches it off.
    Real alpha = 1e-7;
    /// Gravity g [m/s^2] for the dummies' part of the Laplacian: 0 leaves the dummies out of
    /// it (method.md §3.2, last bullet); g > 0 gives each dummy neighbour d of row i the
    /// pressure p_i + rho0 g (y_i - y_d) (PolyMPS), whose known term goes to the right-hand
    /// side. Without it a Laplacian whose re (4.0 l0) reaches past the wall layer misses part
    /// of its support at every wall, and a still tank goes unstable (a growing mode doubles the
    /// bottom-pressure scatter every 5 ms at l0 = 0.01 m).
    Real dummy_gravity = 0;
};

/// The assembled system (-A) p = -b over the unknowns, and the map between rows and particles.
struct System {
    Matrix matrix;                       ///< -A (SPD for Standard and HL) [1/m^2]
    Vector rhs;                          ///< -b [Pa/m^2]
    std::vector<Index> row_of;           ///< row of each particle, -1 if not an unknown
    std::vector<Index> particle_of_row;  ///< particle of each row (ascending)

    Index rows() const { return static_cast<Index>(particle_of_row.size()); }

    // Per-thread buffers of the assembly (reused between calls).
    struct Block {
        std::vector<Index> cols;
        std::vector<Real> vals;
    };
    std::vector<Block> blocks;
    std::vector<Index> row_nnz;
};

/// Laplacian pair coefficient of HL without the 1/n0 (Khayyer & Gotoh 2010), w'' - w'/r
/// [1/m^2], 0 outside (0, re). For w = re/r - 1: 3 re / r^3 (method.md §3.3).
inline Real hl_coefficient(const KoshizukaWeight& w, Real r2) {
    const bool in = (r2 > Real(0)) & (r2 < w.re2);
    const Real r = std::sqrt(in ? r2 : w.re2);
    return in ? Real(3) * w.re / (r * r * r) : Real(0);
}
/// For w = (1 - r/re)^3: w'' - w'/r = 6 (1 - r/re)/re^2 + 3 (1 - r/re)^2 / (re r) [1/m^2].
inline Real hl_coefficient(const CubicWeight& w, Real r2) {
    const bool in = (r2 > Real(0)) & (r2 < w.re2);
    const Real r = std::sqrt(in ? r2 : w.re2);
    const Real t = Real(1) - r * w.inv_re;
    return in ? Real(6) * t * w.inv_re * w.inv_re + Real(3) * t * t * w.inv_re / r : Real(0);
}

/// Assemble (-A) p = -b (see the file comment) into `sys`.
///   x, y:     positions r* [m] of all n particles (sorted as the cell list)
///   u, v:     predicted velocities u* [m/s] (walls and dummies: the wall velocity); read by
///             Mixed, HS and HS_ECS only (may be null for Pnd)
///   nd:       number density n* at r* with the density weight, all particles [1]
///   kind:     Kind of each particle; surface: 1 = Dirichlet p = 0 (fluid or wall)
///   cells:    cell list whose cell size is at least max(w_lap.re, w_src.re)
///   w_lap:    weight of the Laplacian (re = 4.0 l0 in method.md §3.1)
///   w_src:    weight of the number density, of the divergence and of Dn/Dt (re = 2.1 l0)
/// Throws std::invalid_argument for inconsistent parameters (dt, n0, n0_lap, lambda_lap <= 0
/// where used, missing velocities).
template <class Weight>
void assemble(Index n, const Real* x, const Real* y, const Real* u, const Real* v, const Real* nd,
              const std::int32_t* kind, const std::int32_t* surface, const CellListView& cells,
              const Weight& w_lap, const Weight& w_src, const Params& prm, System& sys);

/// Warm start from a pressure field: guess(r) = p[particle_of_row[r]].
void gather_guess(const System& sys, const Real* p, Vector& guess);

/// Write the solution back: unknowns take p = sol(row) (clipped to >= 0 if `clip_negative`,
/// method.md §3.1 item 5), free-surface fluid and wall particles p = 0; dummies are left
/// unchanged (the caller gives them their parent wall pressure, dummy_pressure_from_parent).
void scatter_solution(const System& sys, const Vector& sol, Index n, const std::int32_t* kind,
                      bool clip_negative, Real* p);

}  // namespace wcmps::kernels::ppe
