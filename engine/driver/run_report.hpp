// SPDX-License-Identifier: MIT
/// \file
/// \brief What a run reports at its end: summary.json (parameters, derived values, counters,
/// the errors against the references, the oscillation statistics, the energy budget) and the
/// profile and analytic CSV files. Computed from probes.csv as written (read back), so that
/// every figure can be recomputed from the files.
#pragma once

#include "engine/analysis/probes.hpp"
#include "engine/case/config.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace wcmps {

using ProfileSeries = std::vector<std::vector<std::pair<Real, Profile>>>;

nlohmann::json summary_json(const Simulation& sim, const CaseConfig& cfg, double wall,
                            long long particle_steps, const std::string& status,
                            const Failure* failure, int snapshots);

/// profiles/<name>.csv: t_s, coordinate, value (long format: one row per bin and time).
void write_profiles(const std::filesystem::path& dir, const ProbeSet& probes,
                    const ProfileSeries& profiles);

/// The shallow-water reference of every probe that uses it, sampled where the run sampled the
/// probe (for the plots): analytic.csv (t_s, <probe>_x_m) and profiles/<name>_analytic.csv.
void write_analytic(const std::filesystem::path& dir, const CaseConfig& cfg, const Derived& d,
                    const ProbeSet& probes, const std::vector<std::vector<Real>>& rows,
                    const ProfileSeries& profiles);

/// Oscillation statistics: every wall_pressure probe at every cut-off, and the field
/// statistics at the snapshot times.
nlohmann::json oscillation_json(const CaseConfig& cfg, const Derived& d, const ProbeSet& probes,
                                const std::vector<std::vector<Real>>& rows, Real t_reached,
                                const std::vector<Real>& field_t, const std::vector<Real>& spatial,
                                const std::vector<Real>& hydro);

/// Mechanical energy of the fluid: initial, final and the fraction lost.
nlohmann::json energy_json(const std::vector<std::vector<Real>>& rows);

/// Errors of every probe with a reference.
nlohmann::json errors_json(const CaseConfig& cfg, const Derived& d, const ProbeSet& probes,
                           const std::vector<std::vector<Real>>& rows,
                           const ProfileSeries& profiles, Real t_reached);

}  // namespace wcmps
