// SPDX-License-Identifier: MIT
// Solution of the assembled pressure Poisson equation (method.md §3.2: ICCG, BiCGSTAB fallback).
#include "kernels/linear/ppe_cg.hpp"

#include "kernels/lattice.hpp"
#include "kernels/ppe.hpp"
#include "kernels/weight.hpp"
#include "tests/support/particle_block.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace wcmps {

namespace {

namespace ppe = kernels::ppe;
using namespace kernels::linear;

constexpr Real kL0 = 0.0078125;  // 2^-7 m
constexpr Real kRho0 = 1000;
constexpr Real kDt = 1e-3;

/// A still water column in a tank: 24 fluid columns x 30 fluid rows, 2 wall-layer and 3 dummy
/// rings at the bottom and sides, open at the top; the top two fluid rows are free-surface.
/// Source: a compression growing linearly with depth, n*/n0 - 1 = k (H - y)/H (the shape of
/// the hydrostatic compression), Pnd source b = -(rho0/dt^2) k (H - y)/H.
struct WaterColumn {
    test::ParticleBlock b{34, 35, kL0, 3, 2, 4.25 * kL0, true};
    kernels::KoshizukaWeight wl{4.0 * kL0}, ws{2.1 * kL0};
    std::vector<std::int32_t> surface;
    std::vector<Real> nd;
    ppe::System sys;
    ppe::Params prm;

    WaterColumn() {
        const Real top = 34 * kL0;  // y of the top row
        const auto cl = kernels::square_lattice_constants(wl, kL0);
        const auto cs = kernels::square_lattice_constants(ws, kL0);
        prm.rho0 = kRho0;
        prm.dt = kDt;
        prm.n0 = cs.n0;
        prm.n0_lap = cl.n0;
        prm.lambda_lap = cl.lambda;
        prm.alpha = 1e-7;
        surface.assign(b.n(), 0);
        nd.assign(b.n(), 0);
        for (Index i = 0; i < b.size(); ++i) {
            const auto k = static_cast<std::size_t>(i);
            surface[k] = (b.kind()[i] == kFluid && b.y()[i] >= top - 1.5 * kL0) ? 1 : 0;
            nd[k] = cs.n0 * (1 + 1e-3 * (top - b.y()[i]) / top);
        }
        ppe::assemble(b.size(), b.x(), b.y(), nullptr, nullptr, nd.data(), b.kind(), surface.data(),
                      b.cells.view(), wl, ws, prm, sys);
    }
};

double relative_residual(const ppe::Matrix& m, const Eigen::VectorXd& rhs,
                         const Eigen::VectorXd& x) {
    return (rhs - m * x).norm() / rhs.norm();
}

/// 1-D Laplacian (2, -1) of size n, as a row-major sparse matrix.
ppe::Matrix laplacian_1d(int n, double lower = -1, double upper = -1, double diag = 2) {
    std::vector<Eigen::Triplet<double, Index>> t;
    for (int i = 0; i < n; ++i) {
        t.emplace_back(i, i, diag);
        if (i > 0) t.emplace_back(i, i - 1, lower);
        if (i + 1 < n) t.emplace_back(i, i + 1, upper);
    }
    ppe::Matrix m(n, n);
    m.setFromTriplets(t.begin(), t.end());
    return m;
}

}  // namespace

// 5. ICCG reaches 1e-9 on the assembled system of a still water column, and the pressure grows
// monotonically with depth.
TEST(PpeSolver, StillWaterColumnConvergesAndPressureGrowsWithDepth) {
    WaterColumn wc;
    ASSERT_GT(wc.sys.rows(), 800);
    Eigen::VectorXd x;  // no warm start
    const PpeSolveStats st = solve_ppe(wc.sys.matrix, wc.sys.rhs, x, 1e-9, 1000);
    std::printf(
        "rows %d, nnz %ld: %s, %d iterations, residual %.3e, set-up %.3e s, "
        "iterations %.3e s\n",
        wc.sys.rows(), static_cast<long>(wc.sys.matrix.nonZeros()), to_string(st.method),
        st.iterations, st.residual, st.setup_seconds, st.solve_seconds);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.method, PpeMethod::CgIncompleteCholesky);
    EXPECT_FALSE(st.ic_failed);
    EXPECT_EQ(st.attempts, 1);
    EXPECT_GT(st.iterations, 0);
    EXPECT_LT(st.iterations, 1000);
    EXPECT_LE(st.residual, 1e-9);
    EXPECT_LE(relative_residual(wc.sys.matrix, wc.sys.rhs, x), 1e-9);  // checked here too
    EXPECT_NEAR(relative_residual(wc.sys.matrix, wc.sys.rhs, x), st.residual, 1e-12);
    EXPECT_GE(st.setup_seconds, 0.0);
    EXPECT_GT(st.solve_seconds, 0.0);

    std::vector<Real> p(wc.b.n(), 0);
    ppe::scatter_solution(wc.sys, x, wc.b.size(), wc.b.kind(), false, p.data());
    // Every unknown is compressed: p > 0 everywhere.
    for (Index r = 0; r < wc.sys.rows(); ++r)
        ASSERT_GT(x(r), 0) << r;
    // Along the central column (fluid and the wall layer below it): p falls strictly with
    // height up to the free surface, where it is 0.
    std::vector<std::pair<Real, Real>> column;  // (y, p)
    for (Index i = 0; i < wc.b.size(); ++i)
        if (wc.b.x()[i] == 0 && wc.b.kind()[i] != kDummy)
            column.emplace_back(wc.b.y()[i], p[static_cast<std::size_t>(i)]);
    std::sort(column.begin(), column.end());
    ASSERT_EQ(column.size(), 32u);  // 2 wall-layer rows + 30 fluid rows
    for (std::size_t k = 0; k + 1 < column.size(); ++k) {
        if (column[k + 1].first >= 32.5 * kL0) {  // the free-surface rows
            EXPECT_EQ(column[k + 1].second, 0.0);
            continue;
        }
        EXPECT_GT(column[k].second, column[k + 1].second) << "y = " << column[k].first;
    }
    std::printf("p at the bottom of the central column: %.1f Pa\n", column.front().second);
}

// Eigen's parallel matrix-vector product is row by row: the solution does not depend on the
// thread count.
TEST(PpeSolver, SolutionIsBitwiseIdenticalForOneAndTwoThreads) {
    WaterColumn wc;
    ASSERT_GT(wc.sys.matrix.nonZeros(), 20000);  // above Eigen's threshold for threading
    const int nt = omp_get_max_threads();
    Eigen::VectorXd x1, x2;
    omp_set_num_threads(1);
    const PpeSolveStats s1 = solve_ppe(wc.sys.matrix, wc.sys.rhs, x1, 1e-9, 1000);
    omp_set_num_threads(2);
    const PpeSolveStats s2 = solve_ppe(wc.sys.matrix, wc.sys.rhs, x2, 1e-9, 1000);
    omp_set_num_threads(nt);
    ASSERT_TRUE(s1.converged && s2.converged);
    EXPECT_EQ(s1.iterations, s2.iterations);
    ASSERT_EQ(x1.size(), x2.size());
    for (Eigen::Index r = 0; r < x1.size(); ++r)
        ASSERT_EQ(x1(r), x2(r)) << r;
}

TEST(PpeSolver, WarmStartAtTheSolutionNeedsNoIterations) {
    WaterColumn wc;
    Eigen::VectorXd x;
    ASSERT_TRUE(solve_ppe(wc.sys.matrix, wc.sys.rhs, x, 1e-10, 1000).converged);
    const Eigen::VectorXd solution = x;
    const PpeSolveStats st = solve_ppe(wc.sys.matrix, wc.sys.rhs, x, 1e-9, 1000);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.iterations, 0);
    EXPECT_EQ(st.attempts, 0);
    EXPECT_EQ((x - solution).norm(), 0.0);
    // A nearby warm start (the solution perturbed by 1 %) needs fewer iterations than none.
    Eigen::VectorXd cold;
    const int from_zero = solve_ppe(wc.sys.matrix, wc.sys.rhs, cold, 1e-9, 1000).iterations;
    Eigen::VectorXd warm = solution * 1.01;
    const int from_warm = solve_ppe(wc.sys.matrix, wc.sys.rhs, warm, 1e-9, 1000).iterations;
    EXPECT_LT(from_warm, from_zero);
}

TEST(PpeSolver, WithoutTheFactorisationCgJacobiSolvesTheColumn) {
    WaterColumn wc;
    Eigen::VectorXd x, x_ic;
    const PpeSolveStats st = solve_ppe(wc.sys.matrix, wc.sys.rhs, x, 1e-9, 1000, {false});
    const PpeSolveStats ic = solve_ppe(wc.sys.matrix, wc.sys.rhs, x_ic, 1e-9, 1000);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.method, PpeMethod::CgDiagonal);
    EXPECT_EQ(st.attempts, 1);
    EXPECT_GT(st.iterations, ic.iterations);  // the preconditioner is weaker
    EXPECT_LE(relative_residual(wc.sys.matrix, wc.sys.rhs, x), 1e-9);
    // Both solve the same system: they agree to about the tolerance times the condition.
    EXPECT_LE((x - x_ic).norm(), 1e-6 * x_ic.norm());
}

TEST(PpeSolver, ZeroRightHandSideGivesZero) {
    WaterColumn wc;
    Eigen::VectorXd x = Eigen::VectorXd::Constant(wc.sys.rows(), 5.0);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(wc.sys.rows());
    const PpeSolveStats st = solve_ppe(wc.sys.matrix, zero, x, 1e-9, 100);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(x.norm(), 0.0);
}

// A singular system without a solution (an all-zero row with a non-zero right-hand side): no
// solver can reach the tolerance, since that row's residual stays |rhs_k|. It must be reported
// as not converged, after all three attempts, with a finite x.
TEST(PpeSolver, ZeroRowIsReportedAsNotConverged) {
    const int n = 50, k = 25;
    ppe::Matrix m = laplacian_1d(n);
    for (ppe::Matrix::InnerIterator it(m, k); it; ++it)
        it.valueRef() = 0;  // row k
    for (int r = 0; r < n; ++r)
        for (ppe::Matrix::InnerIterator it(m, r); it; ++it)
            if (it.col() == k) it.valueRef() = 0;  // and column k: still symmetric
    const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(n);
    Eigen::VectorXd x;
    const PpeSolveStats st = solve_ppe(m, rhs, x, 1e-9, 500);
    std::printf("zero row: %s, residual %.3e, attempts %d, total iterations %d\n",
                to_string(st.method), st.residual, st.attempts, st.total_iterations);
    EXPECT_FALSE(st.converged);
    EXPECT_EQ(st.attempts, 3);
    EXPECT_GE(st.residual, 1.0 / std::sqrt(double(n)) - 1e-12);  // |rhs_k| / ||rhs||
    ASSERT_EQ(x.size(), n);
    EXPECT_TRUE(x.allFinite());
    EXPECT_NEAR(relative_residual(m, rhs, x), st.residual, 1e-12);
}

// A strongly non-symmetric matrix (upwinded 1-D convection-diffusion). Its lower triangle,
// read as a symmetric matrix (diagonal 2, off-diagonal -1.9), is indefinite: the incomplete
// Cholesky factorisation fails (Eigen gives up after 10 shifts); CG with the diagonal
// preconditioner does not reach the tolerance on the non-symmetric matrix, which the
// true-residual check catches, and BiCGSTAB takes over.
TEST(PpeSolver, NonSymmetricMatrixFallsBackToBiCgStab) {
    const int n = 200;
    const ppe::Matrix m = laplacian_1d(n, -1.9, -0.1, 2.0);
    Eigen::VectorXd rhs(n);
    for (int i = 0; i < n; ++i)
        rhs(i) = std::sin(0.1 * i) + 1;
    Eigen::VectorXd x;
    const PpeSolveStats st = solve_ppe(m, rhs, x, 1e-9, 2000);
    std::printf("non-symmetric: %s, attempts %d, iterations %d, residual %.3e\n",
                to_string(st.method), st.attempts, st.iterations, st.residual);
    EXPECT_TRUE(st.converged);
    EXPECT_EQ(st.method, PpeMethod::BiCgStabDiagonal);
    EXPECT_TRUE(st.ic_failed);
    EXPECT_EQ(st.attempts, 2);  // CG + Jacobi, then BiCGSTAB + Jacobi
    EXPECT_GT(st.total_iterations, st.iterations);
    EXPECT_LE(relative_residual(m, rhs, x), 1e-9);
}

}  // namespace wcmps
