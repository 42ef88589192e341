// SPDX-License-Identifier: MIT
/// \file
/// \brief MPS weight functions, evaluated from the squared distance with a branchless cut-off.
///
/// Contract: `masked(r2)` returns w(sqrt(r2)) for 0 < r2 < re^2 and exactly 0 otherwise (which
/// excludes the particle itself, r2 = 0, and everything beyond re). It takes no branch, so a
/// loop over a contiguous range of neighbours vectorises.
#pragma once

#include "engine/types.hpp"

#include <cmath>

namespace wcmps::kernels {

/// Third-order polynomial ("spiky") kernel of Shakibaeinia & Jin (2010), method.md §1.1:
///   w(r) = (1 - r/re)^3  for 0 <= r < re,  0 otherwise.            [dimensionless]
/// Finite at r = 0, so there is no singularity as particles approach.
struct CubicWeight {
    Real re;      ///< effective radius [m]
    Real inv_re;  ///< 1 / re [1/m]
    Real re2;     ///< re^2 [m^2]

    explicit CubicWeight(Real radius) : re(radius), inv_re(1 / radius), re2(radius * radius) {}

    Real of_r(Real r) const {
        const Real t = Real(1) - r * inv_re;
        return (r < re) ? t * t * t : Real(0);
    }
    Real masked(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < re2);
        const Real t = Real(1) - std::sqrt(in ? r2 : re2) * inv_re;
        return in ? t * t * t : Real(0);
    }
    /// w'(r) / r = -3 (1 - r/re)^2 / (re r), 0 outside (0, re)   [1/m^2]
    Real masked_dw_over_r(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < re2);
        const Real r = std::sqrt(in ? r2 : re2);
        const Real t = Real(1) - r * inv_re;
        return in ? Real(-3) * t * t * inv_re / r : Real(0);
    }
};

/// Koshizuka & Oka (1996) kernel of standard MPS, method.md §3.1:
///   w(r) = re/r - 1  for 0 < r < re,  0 otherwise.                  [dimensionless]
struct KoshizukaWeight {
    Real re;
    Real inv_re;
    Real re2;

    explicit KoshizukaWeight(Real radius) : re(radius), inv_re(1 / radius), re2(radius * radius) {}

    Real of_r(Real r) const { return (r > 0 && r < re) ? re / r - Real(1) : Real(0); }
    Real masked(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < re2);
        const Real w = re / std::sqrt(in ? r2 : re2) - Real(1);
        return in ? w : Real(0);
    }
    /// w'(r) / r = -re / r^3, 0 outside (0, re)   [1/m^2]
    Real masked_dw_over_r(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < re2);
        const Real r = std::sqrt(in ? r2 : re2);
        return in ? -re / (r * r * r) : Real(0);
    }
};

}  // namespace wcmps::kernels
