// SPDX-License-Identifier: MIT
/// \file
/// \brief HDF5 particle snapshots (one file per output time, every Persistent and Derived field
/// with its SI unit as an attribute) and the XDMF index that ParaView opens as a time series.
#pragma once

#include "engine/particle_store.hpp"

#include <array>
#include <string>
#include <vector>

namespace wcmps::io {

/// The real fields a snapshot holds: every non-scratch field that the run computes. A field
/// the method does not compute (rho of IISPH under WC-MPS, nu_t without SPS, the continuity
/// PND without remedies.pnd = "continuity") is left out rather than written as zeros.
using RealFieldMask = std::array<bool, kNumRealFields>;
/// Every non-scratch field.
RealFieldMask all_output_fields();

struct SnapshotEntry {
    std::string file;  ///< relative to the output folder
    double time;       ///< [s]
    long step;
    Index count;
};

/// Write one snapshot. The file is written under a temporary name and renamed when complete,
/// so a killed run never leaves a truncated snapshot under the final name. Throws on error.
void write_snapshot(const std::string& path, const ParticleStore& s, double time, long step,
                    const RealFieldMask& fields = all_output_fields());

/// Write the XDMF (v3) temporal collection of `entries` (same temp-and-rename rule).
void write_xdmf(const std::string& path, const std::vector<SnapshotEntry>& entries,
                const RealFieldMask& fields = all_output_fields());

/// Tells HDF5 not to close its files at process exit. A file whose write failed (a full disk, a
/// file-size limit) stays open inside HDF5 1.10, and its closing at exit crashes the process
/// after the error was reported; the engine closes every file it writes itself. Call before
/// any other HDF5 function (the apps do, first thing).
void skip_hdf5_exit_cleanup();

/// Read back the named real field of a snapshot (tests, restart).
std::vector<double> read_snapshot_field(const std::string& path, const std::string& name);
/// Read a scalar attribute ("time_s", "step") of a snapshot.
double read_snapshot_attribute(const std::string& path, const std::string& name);

}  // namespace wcmps::io
