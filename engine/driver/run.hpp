// SPDX-License-Identifier: MIT
/// \file
/// \brief Runs a case to its end time with probes, snapshots, a progress line and a summary.
/// The output folder appears only when the run is complete; a failed run is kept beside it as
/// <out>.failed and an interrupted one as <out>.interrupted, so neither destroys an earlier
/// result (engine/driver/output_folder.hpp has the rule of what may be replaced).
#pragma once

#include "engine/case/config.hpp"

#include <string>

namespace wcmps {

struct RunOptions {
    std::string out_dir;               ///< final output folder
    bool quiet = false;                ///< no banner and no progress line
    double progress_interval_s = 2.0;  ///< wall time between progress lines [s]
    /// Continue from this checkpoint (io/checkpoint.hpp) instead of t = 0. The case must match
    /// the checkpoint's (restart_signature); time.end and the output keys may differ.
    std::string restart;
};

enum ExitCode : int {
    kExitOk = 0,
    kExitBadInput = 2,     ///< malformed or impossible case, refused --out or --restart
    kExitBlowUp = 3,       ///< the run stopped: blow-up, escaping particles, out of memory
    kExitIoError = 4,      ///< could not write the results (the message names path and error)
    kExitInterrupted = 5,  ///< SIGINT or SIGTERM: stopped cleanly after a checkpoint
};

struct RunResult {
    int exit_code = kExitOk;
    std::string out_dir;  ///< where the results are (the .failed folder after a failure)
    std::string message;  ///< failure message, empty on success
};

/// Runs the case. Returns the exit status with a one-line message (empty when it is 0). Throws
/// CaseError (bad case, refused restart, resources that do not fit: exit 2), OutputRefused
/// (--out names a place it may not write: exit 2) and OutputError (exit 4).
RunResult run_case(const CaseConfig& cfg, const RunOptions& opt);

/// A duration as the progress line prints it: "mm:ss", "h:mm:ss", "d d hh:mm:ss", or
/// "> 100 days"; "--:--" when unknown (never negative).
std::string duration_text(double seconds);

}  // namespace wcmps
