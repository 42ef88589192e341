// SPDX-License-Identifier: MIT
/// \file
/// \brief The front of the shallow-water dam break, which bounds how far the flow can reach (the
/// scene truncates the channel by it): the Ritter (1892) dry-bed front at 2 c0, c0 = sqrt(g h0),
/// or the Stoker (1957) bore of speed s into a still layer h1, behind it the plateau (h2, u2)
/// with u2 + 2 sqrt(g h2) = 2 c0, s = sqrt(g h2 (h2 + h1) / (2 h1)) and u2 = s (1 - h1/h2) [SI
/// units]. The whole solution, built on this, is analysis' (engine/analysis/shallow_water.hpp).
#pragma once

namespace wcmps {

struct DamBreakFront {
    double speed = 0;  ///< 2 c0 (Ritter, dry bed) or s (Stoker, wet bed) [m/s]
    double h2 = 0;     ///< plateau depth behind the bore (wet bed; 0 on a dry bed) [m]
    double u2 = 0;     ///< plateau velocity (wet bed; 0 on a dry bed) [m/s]
    bool wet = false;  ///< h1 > 0
};

/// The front for a reservoir of depth h0 released onto a layer of depth h1 (0: dry bed).
/// Throws std::invalid_argument unless h0 > h1 >= 0 and g > 0.
DamBreakFront dam_break_front(double h0, double h1, double g);

}  // namespace wcmps
