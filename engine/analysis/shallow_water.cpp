// SPDX-License-Identifier: MIT
#include "engine/analysis/shallow_water.hpp"

#include "engine/scene/dam_break_front.hpp"

#include <cmath>

namespace wcmps::shallow_water {

DamBreak::DamBreak(double h0, double h1, double x0, double g)
    : h0_(h0), h1_(h1), x0_(x0), g_(g), c0_(std::sqrt(g * h0)) {
    const DamBreakFront f = dam_break_front(h0, h1, g);  // throws on bad arguments
    h2_ = f.h2;
    u2_ = f.u2;
    speed_ = f.speed;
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
