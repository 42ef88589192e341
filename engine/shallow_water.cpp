// SPDX-License-Identifier: MIT
#include "engine/shallow_water.hpp"

#include <cmath>
#include <stdexcept>

namespace wcmps::shallow_water {

DamBreak::DamBreak(double h0, double h1, double x0, double g)
    : h0_(h0), h1_(h1), x0_(x0), g_(g), c0_(std::sqrt(g * h0)) {
    if (!(h0 > 0) || h1 < 0 || !(h1 < h0) || !(g > 0))
        throw std::invalid_argument("DamBreak: need h0 > h1 >= 0 and g > 0");
    if (h1 == 0) {
        speed_ = 2 * c0_;
        return;
    }
    // Bisection on h2 in (h1, h0): f(h2) = u2 + 2 sqrt(g h2) - 2 c0 rises from
    // 2 sqrt(g h1) - 2 c0 < 0 at h2 = h1 to u2(h0) > 0 at h2 = h0.
    double lo = h1, hi = h0;
    for (int k = 0; k < 200; ++k) {
        const double h2 = 0.5 * (lo + hi);
        const double s = std::sqrt(g * h2 * (h2 + h1) / (2 * h1));
        const double u2 = s * (1 - h1 / h2);
        (u2 + 2 * std::sqrt(g * h2) - 2 * c0_ > 0 ? hi : lo) = h2;
    }
    h2_ = 0.5 * (lo + hi);
    speed_ = std::sqrt(g * h2_ * (h2_ + h1) / (2 * h1));
    u2_ = speed_ * (1 - h1 / h2_);
}

State DamBreak::at(double x, double t) const {
    if (!(t > 0)) return x < x0_ ? State{h0_, 0} : State{h1_, 0};
    const double xi = (x - x0_) / t;
    if (xi <= -c0_) return {h0_, 0};
    if (xi >= speed_) return {h1_, 0};
    const double hr = (2 * c0_ - xi) * (2 * c0_ - xi) / (9 * g_);  // rarefaction fan
    const double ur = 2 * (xi + c0_) / 3;
    if (!wet()) return {hr, ur};
    // Wet bed: the fan ends where it meets the plateau, xi = u2 - c2.
    const double c2 = std::sqrt(g_ * h2_);
    return xi < u2_ - c2 ? State{hr, ur} : State{h2_, u2_};
}

}  // namespace wcmps::shallow_water
