// SPDX-License-Identifier: MIT
/// \file
/// \brief Continuing a run from its checkpoint (io/checkpoint.hpp): the checks made before
/// anything is written, and the particles put back into the Simulation.
///
/// Where the scene is the one the checkpoint was taken in, the particles are restored as they
/// were and the continued run is bit for bit the uninterrupted one. With tank.truncate (the
/// default) a later time.end models a longer channel: then every particle of the checkpoint is
/// placed at its place in the longer scene (matched through its initial position), the part of
/// the channel beyond the old cut starts from rest as an uninterrupted run has it (no signal
/// of the flow reaches there before the checkpoint's time, by the truncation rule), and the
/// old cut's end wall is gone.
#pragma once

#include "engine/case/config.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace wcmps {

struct RestartSource {
    std::string path;     ///< the checkpoint file
    io::Checkpoint ck;    ///< its contents (the particles, states and case)
    CaseConfig original;  ///< the case it was written with
    nlohmann::json run_state;
};

/// Reads the checkpoint and checks it against `cfg`: the same case and settings except the
/// keys a restart may change (restart_signature), and a time.end not before the checkpoint's
/// time. Throws CaseError naming the problem.
RestartSource read_restart(const std::string& path, const CaseConfig& cfg);

/// Puts the checkpoint's state into `sim` (built from the restart's case). Returns false if
/// the scene is the checkpoint's (bit for bit), true if the particles were placed into a
/// longer channel. Throws CaseError if they do not fit.
bool restore_from_checkpoint(Simulation& sim, const RestartSource& r);

}  // namespace wcmps
