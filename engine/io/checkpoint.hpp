// SPDX-License-Identifier: MIT
/// \file
/// \brief HDF5 checkpoints: the whole state of a run, so that `--restart FILE` continues it
/// bit for bit (issue 7). A checkpoint holds every non-scratch particle field (fields.hpp),
/// the resolved case (TOML text), the engine's scalar state (time, step, dt history, maxima,
/// counters, lost particles) and the run's state (probe rows so far, output bookkeeping), the
/// last two as JSON text. Written under a temporary name and renamed when complete, so a run
/// killed during the write keeps the previous checkpoint.
#pragma once

#include "engine/particle_store.hpp"

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace wcmps::io {

/// Layout version of the file: a checkpoint of another version is refused.
// 2: probe rows end with the fluid energies; 3: probes.csv embedded as text, not JSON rows
inline constexpr int kCheckpointVersion = 3;

/// A checkpoint that cannot be used (unreadable, another version or field layout).
struct CheckpointError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Checkpoint {
    double time = 0;  ///< [s]
    long step = 0;
    std::string case_name;
    std::string case_toml;    ///< the resolved case the run was started with
    std::string case_dir;     ///< folder of its case file (reference data are relative to it)
    std::string sim_state;    ///< Simulation::save_state() (JSON)
    std::string run_state;    ///< run_case's own state (JSON)
    ParticleStore particles;  ///< every non-scratch field
    /// probes.csv up to the checkpoint, embedded so that the checkpoint alone continues the
    /// run with its whole history. Writing: the first `probes_bytes` bytes of `probes_file`
    /// are copied in pieces (bounded memory); reading: `probes_bytes` is the embedded size and
    /// read_checkpoint_probes() streams the text.
    std::string probes_file;
    std::uint64_t probes_bytes = 0;
};

void write_checkpoint(const std::string& path, const Checkpoint& c);

/// Read a checkpoint; throws CheckpointError naming the problem.
Checkpoint read_checkpoint(const std::string& path);

/// The embedded probes.csv text of a checkpoint, handed to `sink` in pieces.
void read_checkpoint_probes(const std::string& path,
                            const std::function<void(const char*, std::size_t)>& sink);

}  // namespace wcmps::io
