// SPDX-License-Identifier: MIT
/// \file
/// \brief Test support: the small scenes several tests share.
#pragma once

#include <string>

namespace wcmps::test {

/// A still tank: 0.4 m x 0.3 m of water in a 0.4 m x 0.4 m tank, l0 = 0.01 m (1200 fluid
/// particles), c0 = 20 m/s, to t = 1 s.
inline const std::string kStillTank = R"(
[case]
name = "still"
[tank]
length = 0.4
height = 0.4
[water.w]
x_min = 0.0
x_max = 0.4
y_max = 0.3
[particles]
spacing = 0.01
[eos]
sound_speed = 20.0
[time]
end = 1.0
)";

/// The same tank with plain WC-MPS (remedies.preset = "none", not the engine's default quiet
/// preset): the scheme the still-tank tests' bounds were measured with. A test that means the
/// preset asks for it (--set remedies.preset=quiet wins over this).
inline const std::string kStillTankPlain = kStillTank + R"(
[remedies]
preset = "none"
)";

/// Still water 0.4 m deep in a 1 m x 0.6 m tank (a fill) around a box 0.1 m x 0.07 m held under
/// water at [0.35, 0.45] x [0.15, 0.22] m, l0 = 0.01 m, c0 = 20 m/s, to t = 1.5 s, no snapshots:
/// the scene of the loads' and the body sensors' still-water checks (add probes after it).
inline const std::string kPoolWithBox = R"(
[case]
name = "pool_with_box"
[tank]
length = 1.0
height = 0.6
[water.pool]
shape = "fill"
seed = [0.2, 0.2]
level = 0.4
[solids.block]
shape = "box"
x_min = 0.35
x_max = 0.45
y_min = 0.15
y_max = 0.22
[particles]
spacing = 0.01
[eos]
sound_speed = 20.0
[time]
end = 1.5
[output]
snapshots = false
)";

/// The Zhou et al. (1999) case shipped in cases/.
inline std::string zhou_case_path() {
    return std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml";
}

}  // namespace wcmps::test
