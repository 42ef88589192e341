// SPDX-License-Identifier: MIT
/// \file
/// \brief Runs a case to its end time with probes, snapshots, a progress line and a summary;
/// the output folder appears only when the run is complete, so a failed run never destroys an
/// earlier result (it is kept beside it as <out>.failed).
#pragma once

#include "engine/case_config.hpp"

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
    kExitBadInput = 2,     ///< malformed or impossible case (CaseError)
    kExitBlowUp = 3,       ///< the run stopped: blow-up or escaping particles
    kExitIoError = 4,      ///< could not write the results
    kExitInterrupted = 5,  ///< SIGINT or SIGTERM: stopped cleanly after a checkpoint
};

struct RunResult {
    int exit_code = kExitOk;
    std::string out_dir;  ///< where the results are (the .failed folder after a failure)
    std::string message;  ///< failure message, empty on success
};

RunResult run_case(const CaseConfig& cfg, const RunOptions& opt);

}  // namespace wcmps
