// SPDX-License-Identifier: MIT
/// \file
/// \brief Analytic dam-break solutions of the shallow-water equations, the references where no
/// measurement exists (LaRocque 2013, Janosi 2004; shared/data/experiments/README.md):
/// Ritter (1892) for a dry bed and Stoker (1957) for a wet bed. The dam is at x0, the reservoir
/// depth h0 upstream, h1 downstream (0: dry), released at t = 0 [SI units].
///
/// Ritter, for xi = (x - x0)/t and c0 = sqrt(g h0):
///   h = h0, u = 0                              for xi <= -c0
///   h = (2 c0 - xi)^2 / (9 g), u = 2 (xi + c0)/3  for -c0 < xi < 2 c0
///   h = 0                                      for xi >= 2 c0.
/// Stoker: the same rarefaction down to a constant state (h2, u2), then a bore of speed s into
/// the still layer h1, with u2 + 2 sqrt(g h2) = 2 c0 (Riemann invariant across the rarefaction)
/// and the bore conditions s = sqrt(g h2 (h2 + h1) / (2 h1)), u2 = s (1 - h1/h2).
#pragma once

namespace wcmps::shallow_water {

struct State {
    double h;  ///< depth [m]
    double u;  ///< depth-averaged velocity [m/s]
};

class DamBreak {
  public:
    DamBreak(double h0, double h1, double x0, double g);

    /// Depth and velocity at (x, t), t > 0.
    State at(double x, double t) const;
    /// Position of the front (dry bed) or bore (wet bed) at time t [m].
    double front(double t) const { return x0_ + speed_ * t; }
    double front_speed() const { return speed_; }  ///< 2 c0 (Ritter) or s (Stoker) [m/s]
    double h2() const { return h2_; }              ///< plateau depth (wet bed) [m]
    double u2() const { return u2_; }              ///< plateau velocity (wet bed) [m/s]
    double c0() const { return c0_; }
    bool wet() const { return h1_ > 0; }

  private:
    double h0_, h1_, x0_, g_, c0_;
    double h2_ = 0, u2_ = 0, speed_ = 0;
};

}  // namespace wcmps::shallow_water
