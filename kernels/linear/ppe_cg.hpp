// SPDX-License-Identifier: MIT
/// \file
/// \brief The linear solvers live in kernels/linear/ (this one and IISPH's relaxed Jacobi,
/// iisph_jacobi.hpp). Iterative solution of the pressure Poisson equation (-A) p = -b assembled by
/// kernels/ppe.hpp (method.md §3.2: ICCG, with BiCGSTAB as the fallback).
///
/// Attempts, in order, each with up to `max_iter` iterations from the warm start:
///   1. ConjugateGradient + IncompleteCholesky (Eigen IC(0) with its default initial shift
///      1e-3, in the natural order of the rows, see below)
///   2. ConjugateGradient + diagonal (Jacobi), if the factorisation failed or 1 did not converge
///   3. BiCGSTAB + diagonal, if 2 did not converge (e.g. a non-symmetric matrix)
///
/// Ordering: the rows are in particle order, i.e. along the Morton curve of the cell sort,
/// which is already a locality ordering. Eigen's default AMD ordering (a fill-reducing order,
/// not meant for an incomplete factorisation) was measured worse on a 15k-row water column
/// (single thread): 42 iterations and 0.11 s set-up, against 30 iterations and 0.06 s in the
/// natural order; CG + Jacobi took 116 iterations, 0.03 s and no set-up, hence the option to
/// skip the factorisation.
/// Convergence is judged on the true relative residual ||rhs - M x|| / ||rhs||, recomputed
/// here with the full matrix (not the solver's recursive estimate). If an attempt's estimate
/// says converged but the true residual does not, it is restarted from its result (at most
/// twice). If no attempt converges, x holds the best finite iterate (the warm start if none)
/// and `converged` is false: the caller decides what to do.
///
/// CG is run with Lower|Upper on the row-major matrix, so that Eigen's sparse matrix-vector
/// products run on the OpenMP threads (row by row: the result does not depend on the thread
/// count); the incomplete Cholesky triangular solves are sequential.
#pragma once

#include "kernels/ppe.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace wcmps::kernels::linear {

/// Which solver produced the returned x.
enum class PpeMethod {
    None,                  ///< nothing run (empty system or zero right-hand side: x = 0)
    CgIncompleteCholesky,  ///< ICCG
    CgDiagonal,            ///< CG with the Jacobi preconditioner
    BiCgStabDiagonal,      ///< BiCGSTAB with the Jacobi preconditioner
};

const char* to_string(PpeMethod m);

struct PpeSolveStats {
    int iterations = 0;        ///< iterations of the attempt that produced x (with its restarts)
    int total_iterations = 0;  ///< over all attempts
    double residual = 0;       ///< true relative residual ||rhs - M x|| / ||rhs|| of x [1]
    PpeMethod method = PpeMethod::None;
    bool converged = false;    ///< residual <= rel_tol
    bool ic_failed = false;    ///< the incomplete Cholesky factorisation failed
    int attempts = 0;          ///< solvers run (0 to 3; an IC that fails to factorise is not run)
    double setup_seconds = 0;  ///< preconditioner set-up (factorisation), all attempts [s]
    double solve_seconds = 0;  ///< iterations (and residual checks), all attempts [s]
};

struct PpeSolveOptions {
    /// Start with ICCG (method.md §3.2); false starts with CG + Jacobi (cheaper per solve
    /// where the factorisation costs more than the iterations it saves).
    bool incomplete_cholesky = true;
};

/// Solve M x = rhs (M = -A of kernels::ppe, symmetric positive definite) to the relative
/// residual rel_tol (method.md §3.2: 1e-8 to 1e-10). x: warm start in (resized to zero if its
/// size does not match), solution out.
PpeSolveStats solve_ppe(const kernels::ppe::Matrix& m, const Eigen::VectorXd& rhs,
                        Eigen::VectorXd& x, double rel_tol, int max_iter,
                        const PpeSolveOptions& options = {});

}  // namespace wcmps::kernels::linear
