// SPDX-License-Identifier: MIT
/// \file
/// \brief MPS weight functions, evaluated from the squared distance with a branchless cut-off.
///
/// Contract: `masked(r2)` returns w(sqrt(r2)) for 0 < r2 < re^2 and exactly 0 otherwise (which
/// excludes the particle itself, r2 = 0, and everything beyond re). It takes no branch, so a
/// loop over a contiguous range of neighbours vectorises.
#pragma once

#include "engine/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
    /// tiny_r2 of the float passes (method.md §1.9): 1e-20 re^2. The self pair's w / tiny then
    /// stays 1e20 / re^2, and a product with it (a pressure sum p_i + p_j in the gradient) below
    /// the float maximum 3.4e38 for any pressure under 3.4e18 re^2 Pa. With 1e-30 re^2 that bound
    /// was 3.4e8 re^2 Pa: 2.8 kPa at re = 2.9 mm, where Martin & Moyce at a/80 overflowed to a
    /// NaN. Still r^2 + tiny == r^2 in float for every r > 4.2e-7 re, so the sums are those that
    /// mask the self pair. [m^2]
    float tiny_r2_single() const { return static_cast<float>(1e-20 * re2); }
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

namespace iisph {

/// Cubic-spline SPH kernel of Monaghan (1992) in 2-D, smoothing length h, support 2h:
///   W(r) = sigma [ 1 - 3/2 q^2 + 3/4 q^3 ]   0 <= q < 1,
///          sigma [ (2 - q)^3 / 4 ]            1 <= q < 2,        q = r / h,
///          0                                  q >= 2,
///   sigma = 10 / (7 pi h^2)  [1/m^2],  so that the integral of W over the plane is 1.
/// Written as W = sigma/4 [ (2 - q)_+^3 - 4 (1 - q)_+^3 ], with no branch.
/// Unlike the MPS weights (kernels/weight.hpp), `masked` includes the particle itself:
/// masked(0) = W(0) = sigma.
struct CubicSpline2D {
    Real h;         ///< smoothing length [m]
    Real inv_h;     ///< 1 / h [1/m]
    Real support;   ///< 2 h [m]
    Real support2;  ///< (2 h)^2 [m^2]
    Real sigma;     ///< 10 / (7 pi h^2) [1/m^2]

    explicit CubicSpline2D(Real smoothing_length)
        : h(smoothing_length),
          inv_h(1 / smoothing_length),
          support(2 * smoothing_length),
          support2(4 * smoothing_length * smoothing_length),
          sigma(Real(10) / (7 * std::numbers::pi_v<Real> * smoothing_length * smoothing_length)) {}

    /// W(r) [1/m^2] for 0 <= r (reference form with branches; for tests and set-up).
    Real of_r(Real r) const {
        const Real q = r * inv_h;
        if (q < 1) return sigma * (1 - Real(1.5) * q * q + Real(0.75) * q * q * q);
        if (q < 2) return sigma * Real(0.25) * (2 - q) * (2 - q) * (2 - q);
        return 0;
    }
    /// W from the squared distance r2 [m^2]: W(0) = sigma at r2 = 0, exactly 0 for r2 >= 4h^2.
    /// Branch-free (vectorises in the neighbour loops).  [1/m^2]
    Real masked(Real r2) const {
        const bool in = r2 < support2;
        const Real q = std::sqrt(in ? r2 : support2) * inv_h;  // q <= 2 (within round-off)
        const Real a = Real(2) - q;
        const Real b0 = Real(1) - q;
        const Real b = b0 > Real(0) ? b0 : Real(0);
        const Real wr = Real(0.25) * sigma * (a * a * a - Real(4) * b * b * b);
        return in ? wr : Real(0);
    }
    /// (dW/dr) / r [1/m^4], so that grad_i W_ij = grad_factor(r_ij^2) (r_i - r_j) [1/m^3]:
    ///   sigma/h^2 (-3 + 9/4 q)            0 < q < 1,
    ///   sigma/h^2 (-3/4 (2 - q)^2 / q)    1 <= q < 2,
    /// and 0 at r = 0 (the self term has no gradient) and for r >= 2h. Branch-free.
    Real grad_factor(Real r2) const {
        const bool in = (r2 > Real(0)) & (r2 < support2);
        const Real q = std::sqrt(in ? r2 : support2) * inv_h;  // in (0, 2]
        const Real a = Real(2) - q;
        const Real inner = Real(-3) + Real(2.25) * q;
        const Real outer = Real(-0.75) * a * a / q;
        const Real g = (q < Real(1) ? inner : outer) * sigma * inv_h * inv_h;
        return in ? g : Real(0);
    }
};

}  // namespace iisph

}  // namespace wcmps::kernels
