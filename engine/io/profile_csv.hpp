// SPDX-License-Identifier: MIT
/// \file
/// \brief A bed or wall profile read from a CSV file (solids.<name>.file, shape "profile"): the
/// form a surveyed profile comes in.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace wcmps {

/// The points of a profile CSV [m]: a header line (e.g. x_m,y_m), then rows of two numbers
/// x, y (comma or blank separated; a UTF-8 byte-order mark, blank lines and trailing empty
/// fields are skipped), at least two. The coordinate `sorted` (0: x, 1: y) must increase
/// strictly from row to row. Throws std::runtime_error naming the file and the line of the
/// first problem: missing, not numeric, a third value, not sorted, too short.
std::vector<std::array<double, 2>> read_profile(const std::string& path, int sorted);

}  // namespace wcmps
