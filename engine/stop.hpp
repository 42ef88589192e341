// SPDX-License-Identifier: MIT
/// \file
/// \brief A stop requested by SIGINT or SIGTERM, honoured within about a second in every phase
/// of a run: set-up (scene building), a step (between its stages and inside the iterations of
/// the implicit solvers) and output. The handlers only set a flag; the engine polls it at points
/// outside OpenMP regions, where it is safe to unwind.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace wcmps {

/// Thrown at a poll point once a stop is requested. A step interrupted this way has been rolled
/// back to its start (Simulation::step), so the state is that of the last complete step.
struct StopRequested : std::runtime_error {
    explicit StopRequested(const std::string& phase)
        : std::runtime_error("stop requested (signal) during " + phase) {}
};

/// The signal that requested the stop (SIGINT, SIGTERM), or 0.
int stop_signal() noexcept;
inline bool stop_requested() noexcept {
    return stop_signal() != 0;
}
/// Throws StopRequested naming `phase` if a stop was requested. Never inside an OpenMP region.
inline void poll_stop(const char* phase) {
    if (stop_requested()) throw StopRequested(phase);
}

/// Installs the SIGINT/SIGTERM handlers for its lifetime (and clears the flag); the previous
/// handlers come back when it ends.
class StopSignals {
  public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

  private:
    struct Saved;
    std::unique_ptr<Saved> saved_;
};

}  // namespace wcmps
