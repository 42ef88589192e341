// SPDX-License-Identifier: MIT
/// \file
/// \brief summary.json "loads": the water's loads on each solid over the run, from probes.csv.
#pragma once

#include "engine/analysis/probes.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace wcmps {

/// For each solid of [solids]: the point its moment is taken about, and for Fx, Fy [N/m] and
/// Mz [N m/m] the least and the largest value with their times, the mean over the run and the
/// last value, from the rows of probes.csv (null without rows).
nlohmann::json loads_json(const ProbeSet& probes, const std::vector<std::vector<Real>>& rows);

}  // namespace wcmps
