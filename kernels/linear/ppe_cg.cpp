// SPDX-License-Identifier: MIT
#include "kernels/linear/ppe_cg.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>

#include <chrono>
#include <cmath>
#include <limits>

namespace wcmps::kernels::linear {

namespace {

using Matrix = kernels::ppe::Matrix;
using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

/// ||rhs - M x|| / ||rhs|| with the full matrix; +inf for a non-finite x or residual.
double true_residual(const Matrix& m, const Eigen::VectorXd& rhs, const Eigen::VectorXd& x,
                     double rhs_norm) {
    if (!x.allFinite()) return std::numeric_limits<double>::infinity();
    const double r = (rhs - m * x).norm() / rhs_norm;
    return std::isfinite(r) ? r : std::numeric_limits<double>::infinity();
}

struct Best {
    Eigen::VectorXd x;
    double residual;
    int iterations = 0;
    PpeMethod method = PpeMethod::None;
};

/// Run one solver from the warm start x0; restart from its result (at most twice) when its own
/// estimate reports success but the true residual is above the tolerance.
template <class Solver>
void run_attempt(Solver& solver, PpeMethod method, const Matrix& m, const Eigen::VectorXd& rhs,
                 const Eigen::VectorXd& x0, double rhs_norm, double rel_tol, int max_iter,
                 PpeSolveStats& st, Best& best) {
    ++st.attempts;
    const auto t0 = Clock::now();
    Eigen::VectorXd xi = x0;
    int iters = 0;
    double res = std::numeric_limits<double>::infinity();
    for (int pass = 0; pass < 3 && iters < max_iter; ++pass) {
        solver.setTolerance(rel_tol);
        solver.setMaxIterations(max_iter - iters);
        xi = solver.solveWithGuess(rhs, xi);
        iters += static_cast<int>(solver.iterations());
        res = true_residual(m, rhs, xi, rhs_norm);
        if (res <= rel_tol || solver.info() != Eigen::Success || !xi.allFinite()) break;
    }
    st.solve_seconds += seconds_between(t0, Clock::now());
    st.total_iterations += iters;
    if (res < best.residual) {
        best.x = xi;
        best.residual = res;
        best.iterations = iters;
        best.method = method;
    }
}

}  // namespace

const char* to_string(PpeMethod m) {
    switch (m) {
        case PpeMethod::None:
            return "none";
        case PpeMethod::CgIncompleteCholesky:
            return "cg+ichol";
        case PpeMethod::CgDiagonal:
            return "cg+jacobi";
        case PpeMethod::BiCgStabDiagonal:
            return "bicgstab+jacobi";
    }
    return "?";
}

PpeSolveStats solve_ppe(const Matrix& m, const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                        double rel_tol, int max_iter, const PpeSolveOptions& options) {
    PpeSolveStats st;
    const Eigen::Index n = m.rows();
    if (x.size() != n || !x.allFinite()) x = Eigen::VectorXd::Zero(n);
    const double rhs_norm = rhs.norm();
    if (n == 0 || rhs_norm == 0) {  // the solution of M x = 0 is 0 (M non-singular)
        x.setZero();
        st.converged = true;
        return st;
    }
    if (!std::isfinite(rhs_norm)) {  // nothing sensible to solve
        st.residual = std::numeric_limits<double>::infinity();
        return st;
    }

    Best best;
    best.x = x;
    best.residual = true_residual(m, rhs, x, rhs_norm);
    if (best.residual <= rel_tol) {  // the warm start is already the solution
        st.residual = best.residual;
        st.converged = true;
        return st;
    }
    const Eigen::VectorXd x0 = x;

    // 1. ICCG (method.md §3.2 [Rec]: Eigen ConjugateGradient with IncompleteCholesky), in the
    //    natural (Morton) order of the rows.
    if (options.incomplete_cholesky) {
        using Ic = Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<Index>>;
        Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Ic> cg;
        const auto t0 = Clock::now();
        cg.compute(m);
        st.setup_seconds += seconds_between(t0, Clock::now());
        if (cg.preconditioner().info() == Eigen::Success) {
            run_attempt(cg, PpeMethod::CgIncompleteCholesky, m, rhs, x0, rhs_norm, rel_tol,
                        max_iter, st, best);
        } else {
            st.ic_failed = true;
        }
    }
    // 2. CG with the diagonal preconditioner.
    if (!(best.residual <= rel_tol)) {
        Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper,
                                 Eigen::DiagonalPreconditioner<double>>
            cg;
        const auto t0 = Clock::now();
        cg.compute(m);
        st.setup_seconds += seconds_between(t0, Clock::now());
        run_attempt(cg, PpeMethod::CgDiagonal, m, rhs, x0, rhs_norm, rel_tol, max_iter, st, best);
    }
    // 3. BiCGSTAB (method.md §3.2: the fallback if the matrix is not symmetric).
    if (!(best.residual <= rel_tol)) {
        Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> bicg;
        const auto t0 = Clock::now();
        bicg.compute(m);
        st.setup_seconds += seconds_between(t0, Clock::now());
        run_attempt(bicg, PpeMethod::BiCgStabDiagonal, m, rhs, x0, rhs_norm, rel_tol, max_iter, st,
                    best);
    }

    x = best.x;
    st.residual = best.residual;
    st.iterations = best.iterations;
    st.method = best.method;
    st.converged = best.residual <= rel_tol;
    return st;
}

}  // namespace wcmps::kernels::linear
