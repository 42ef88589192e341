// SPDX-License-Identifier: MIT
/// \file
/// \brief The single-precision pressure-gradient pass (solver.precision = "single",
/// method.md §1.9), in its own file beside pressure.cpp.
#pragma once

#include "kernels/pressure.hpp"
#include "kernels/weight.hpp"

namespace wcmps::kernels::detail {

/// q = p / n for every particle (the pnd-weighted form's scratch, GradientExtras::p_over_n).
void pressure_over_density(Index n, const Real* p, const Real* nd, Real* q);

/// pressure_gradient with GradientExtras::precision = Single.
void pressure_gradient_single(GradientForm form, Index n, const Real* x, const Real* y,
                              const Real* p, const Real* p_min, const Real* nd,
                              const std::int32_t* kind, const CellListView& cells,
                              const CubicWeight& w, Real coef, Real* gx, Real* gy,
                              const GradientExtras& ex);

}  // namespace wcmps::kernels::detail
