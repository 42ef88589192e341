// SPDX-License-Identifier: MIT
/// \file
/// \brief The single-precision pressure-gradient pass (solver.precision = "single",
/// method.md §1.9), in its own file beside pressure.cpp, and the dispatch over the gradient
/// forms that both use.
#pragma once

#include "kernels/pressure.hpp"
#include "kernels/weight.hpp"

namespace wcmps::kernels::detail {

/// f.template operator()<F, kFlag>() for the run-time form and flag: the one switch of the
/// double and the single pressure-gradient passes over their compile-time variants.
template <class Fn>
inline void with_gradient_form(GradientForm form, bool flag, Fn&& f) {
    const auto go = [&]<GradientForm F>() {
        if (flag)
            f.template operator()<F, true>();
        else
            f.template operator()<F, false>();
    };
    switch (form) {
        case GradientForm::Plain:
            return go.template operator()<GradientForm::Plain>();
        case GradientForm::MinI:
            return go.template operator()<GradientForm::MinI>();
        case GradientForm::Symmetric:
            return go.template operator()<GradientForm::Symmetric>();
        case GradientForm::Cmps:
            return go.template operator()<GradientForm::Cmps>();
        case GradientForm::CmpsI:
            return go.template operator()<GradientForm::CmpsI>();
        case GradientForm::PndWeighted:
            return go.template operator()<GradientForm::PndWeighted>();
    }
}

/// q = p / n for every particle (the pnd-weighted form's scratch, GradientExtras::p_over_n).
void pressure_over_density(Index n, const Real* p, const Real* nd, Real* q);

/// pressure_gradient with GradientExtras::precision = Single.
void pressure_gradient_single(GradientForm form, Index n, const Real* x, const Real* y,
                              const Real* p, const Real* p_min, const Real* nd,
                              const std::int32_t* kind, const CellListView& cells,
                              const CubicWeight& w, Real coef, Real* gx, Real* gy,
                              const GradientExtras& ex);

}  // namespace wcmps::kernels::detail
