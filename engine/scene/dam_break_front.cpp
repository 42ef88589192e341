// SPDX-License-Identifier: MIT
#include "engine/scene/dam_break_front.hpp"

#include <cmath>
#include <stdexcept>

namespace wcmps {

DamBreakFront dam_break_front(double h0, double h1, double g) {
    const double c0 = std::sqrt(g * h0);
    if (!(h0 > 0) || h1 < 0 || !(h1 < h0) || !(g > 0))
        throw std::invalid_argument("DamBreak: need h0 > h1 >= 0 and g > 0");
    DamBreakFront f;
    if (h1 == 0) {
        f.speed = 2 * c0;
        return f;
    }
    f.wet = true;
    // Bisection on h2 in (h1, h0): F(h2) = u2 + 2 sqrt(g h2) - 2 c0 rises from
    // 2 sqrt(g h1) - 2 c0 < 0 at h2 = h1 to u2(h0) > 0 at h2 = h0.
    double lo = h1, hi = h0;
    for (int k = 0; k < 200; ++k) {
        const double h2 = 0.5 * (lo + hi);
        const double s = std::sqrt(g * h2 * (h2 + h1) / (2 * h1));
        const double u2 = s * (1 - h1 / h2);
        (u2 + 2 * std::sqrt(g * h2) - 2 * c0 > 0 ? hi : lo) = h2;
    }
    f.h2 = 0.5 * (lo + hi);
    f.speed = std::sqrt(g * f.h2 * (f.h2 + h1) / (2 * h1));
    f.u2 = f.speed * (1 - h1 / f.h2);
    return f;
}

}  // namespace wcmps
