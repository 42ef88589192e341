// SPDX-License-Identifier: MIT
/// \file
/// \brief A time series read from a CSV file: the measured references and peer results that a
/// case names, which the case loader checks when it loads the case and the analysis compares a
/// run with (engine/analysis/validation.hpp, in the same namespace).
#pragma once

#include <string>
#include <vector>

namespace wcmps::validation {

/// A reference series in simulation time and SI units: t = t_csv * t_scale - origin,
/// v = v_csv * value_scale. The file has a header line, then rows "time, value" (comma or blank
/// separated; further columns ignored; blank lines skipped): at least two, time increasing
/// strictly. Throws std::runtime_error naming the file (and the line) when it is missing or
/// malformed; the case loader calls it for every reference a case names.
struct Series {
    std::vector<double> t, v;
};
Series read_reference(const std::string& path, double t_scale, double value_scale, double origin);

}  // namespace wcmps::validation
