// SPDX-License-Identifier: MIT
/// \file
/// \brief MPS weight functions, evaluated from the squared distance with a branchless cut-off.
///
/// Contract: `masked(r2)` returns w(sqrt(r2)) for 0 < r2 < re^2 and exactly 0 otherwise (which
/// excludes the particle itself, r2 = 0, and everything beyond re). It takes no branch, so a
/// loop over a contiguous range of neighbours vectorises.
#pragma once

#include "engine/types.hpp"

#include <algorithm>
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
    /// w(r) for 0 <= r < re, 0 beyond: the particle itself (r2 = 0) is *not* excluded and
    /// gets w(0) = 1. One compare and one select instead of two compares, a mask and two
    /// selects. Only for sums whose every term also carries a factor that is exactly zero for
    /// j = i (u_j - u_i, r_j - r_i): there the self pair adds +0 and the sums are bit-identical
    /// to those with masked().
    Real masked_with_self(Real r2) const {
        const Real t = Real(1) - std::sqrt(r2) * inv_re;
        return r2 < re2 ? t * t * t : Real(0);
    }
    /// Added to r^2 where a sum divides by it and takes the self pair: keeps w / r^2 finite
    /// (at most 1e30 / re^2) at r = 0, and r^2 + tiny == r^2 in double for every r > 1e-7 re,
    /// so the sums are bit-identical to those that mask the self pair. [m^2]
    Real tiny_r2() const { return Real(1e-30) * re2; }
    /// w'(r) / r = -3 (1 - r/re)^2 / (re r), 0 outside (0, re)   [1/m^2]
    Real masked_dw_over_r(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < re2);
        const Real r = std::sqrt(in ? r2 : re2);
        const Real t = Real(1) - r * inv_re;
        return in ? Real(-3) * t * t * inv_re / r : Real(0);
    }
    /// w, w'/r and w/r^2 together from one sqrt and one division, for the passes that need
    /// all three (the density moments): a division costs as much as the rest of a candidate.
    struct Terms {
        Real w;          ///< w(r)           [1]
        Real dw_over_r;  ///< w'(r) / r      [1/m^2]
        Real w_over_r2;  ///< w(r) / r^2     [1/m^2]
    };
    /// The three for 0 <= r < re, with the particle itself (r2 = 0) *not* excluded: there
    /// w = 1 exactly (the caller subtracts it), w'/r = 0 and w/r^2 = 1e30 / re^2 (finite, so
    /// that every product with r_j - r_i = 0 is 0). No compare, no select: the cut-off is
    /// max(1 - r/re, 0), and 1/r = r / (r^2 + tiny) shares the one division with w/r^2. Beyond
    /// r > 1e-7 re the terms equal masked() and masked_dw_over_r() up to round-off.
    Terms terms_with_self(Real r2) const {
        const Real r = std::sqrt(r2);
        const Real inv_r2 = Real(1) / (r2 + tiny_r2());
        const Real t = std::max(Real(1) - r * inv_re, Real(0));
        const Real t2 = t * t;
        const Real wr = t2 * t;
        return {wr, Real(-3) * inv_re * t2 * (r * inv_r2), wr * inv_r2};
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
    /// This kernel is singular at r = 0, so the self pair must stay masked: the same as masked().
    Real masked_with_self(Real r2) const { return masked(r2); }
    Real tiny_r2() const { return Real(1e-30) * re2; }
    /// w'(r) / r = -re / r^3, 0 outside (0, re)   [1/m^2]
    Real masked_dw_over_r(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < re2);
        const Real r = std::sqrt(in ? r2 : re2);
        return in ? -re / (r * r * r) : Real(0);
    }
};

}  // namespace wcmps::kernels
