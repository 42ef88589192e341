// SPDX-License-Identifier: MIT
/// \file
/// \brief Internals shared by the step files of Simulation (simulation.cpp, step_mps.cpp,
/// step_iisph.cpp): the phase timer and the state of the implicit solvers. Not installed.
#pragma once

#include "engine/ppe_solver.hpp"
#include "engine/simulation.hpp"
#include "kernels/iisph.hpp"
#include "kernels/ppe.hpp"

#include <omp.h>

namespace wcmps {

/// Adds the wall time of its scope to a PhaseTimes entry [s].
class ScopedTimer {
  public:
    explicit ScopedTimer(double& acc) : acc_(acc), t0_(omp_get_wtime()) {}
    ~ScopedTimer() { acc_ += omp_get_wtime() - t0_; }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;

  private:
    double& acc_;
    double t0_;
};

/// State the implicit solvers keep from step to step.
struct Simulation::Implicit {
    // Implicit MPS (method.md §3): the assembled system is reused so that its buffers are
    // reallocated only when it grows; the solution is the warm start of the next solve.
    kernels::ppe::System system;
    kernels::ppe::Params ppe;
    Eigen::VectorXd solution;
    // IISPH (method.md §5).
    kernels::iisph::CubicSpline2D spline{1.0};
    kernels::iisph::Params iisph;
    kernels::iisph::SolveControl control;
};

}  // namespace wcmps
