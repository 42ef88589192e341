// SPDX-License-Identifier: MIT
/// \file
/// \brief What a run will take, estimated from the case before anything is allocated: the
/// particles, the least number of steps, the peak memory and the size of the output; what this
/// process may use (memory, disk, cores); and the refusal, naming the key that drives the
/// figure, of a run that cannot fit or cannot end.
#pragma once

#include "engine/case/config.hpp"

#include <filesystem>
#include <string>

namespace wcmps {

/// The most steps a run may need (time.end over the upper bound of the time step). Beyond it
/// a run cannot end in a sane time (1e9 steps of the smallest case take days), and the clock's
/// round-off grows to a visible share of the step.
inline constexpr double kMaxSteps = 1e9;

struct ResourceEstimate {
    double fluid = 0;           ///< fluid particles at t = 0 (an upper bound: overlaps counted)
    double boundary = 0;        ///< wall, dummy and gate particles
    double particles = 0;       ///< all particles
    double dt_upper_s = 0;      ///< upper bound of the time step [s]
    double steps = 0;           ///< least number of steps to time.end
    double probe_rows = 0;      ///< rows of probes.csv
    double snapshots = 0;       ///< snapshot files
    double memory_bytes = 0;    ///< peak resident memory [B]
    double output_bytes = 0;    ///< size of the output folder at the end [B]
    double snapshot_bytes = 0;  ///< one snapshot file [B]
    double probes_bytes = 0;    ///< probes.csv [B]
    double analysis_bytes = 0;  ///< memory of the analysis of probes.csv at the end [B]
};

ResourceEstimate estimate_resources(const CaseConfig& c);

/// What this process may use.
struct ResourceLimits {
    double memory_bytes = 0;  ///< memory it may allocate [B]
    std::string memory_from;  ///< where that figure comes from
    double disk_bytes = -1;   ///< free space on the output folder's file system [B] (< 0: unknown)
    std::filesystem::path disk_at;  ///< the folder whose file system was asked
};

/// The memory available to the process (the least of MemAvailable, the cgroup's limit, the
/// address-space and data rlimits, and limits.max_memory) and the free disk space at `out_dir`
/// (its nearest existing ancestor).
ResourceLimits resource_limits(const CaseConfig& c, const std::filesystem::path& out_dir);

/// Throws CaseError (exit status 2) if the run cannot end in kMaxSteps steps, or needs more
/// memory or disk than the limits give, naming the key that drives the figure.
void check_resources(const CaseConfig& c, const ResourceEstimate& e, const ResourceLimits& l);

/// Cores this process may run on: its CPU affinity, capped by a cgroup CPU quota.
int usable_cores();

/// Bytes as text: "512 B", "3.4 MB", "2.1 GB" (powers of 1000).
std::string format_bytes(double bytes);

}  // namespace wcmps
