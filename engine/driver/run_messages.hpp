// SPDX-License-Identifier: MIT
/// \file
/// \brief What a run prints on stderr: the banner before the time loop (particles, method,
/// time step, threads, memory, disk, where the results go), the progress line with its ETA, and
/// the closing line of a completed run.
#pragma once

#include "engine/case/config.hpp"
#include "engine/driver/output_folder.hpp"
#include "engine/driver/resources.hpp"
#include "engine/simulation.hpp"

#include <string>

namespace wcmps {

/// v printed with the printf format f (one conversion of a double), e.g. ("%.3g", 0.012345).
std::string printf_text(const char* f, double v);

/// The thread count and where it comes from, with a warning when it exceeds the cores.
std::string threads_line();

/// The banner of a run: the scene, the method and its derived values, the threads, the
/// resources against their limits, and the folders of the results.
void print_banner(const Simulation& sim, const CaseConfig& cfg, const ResourceEstimate& e,
                  const ResourceLimits& lim, const OutputFolder& folder);

/// The progress line after `wall` seconds: time reached, step, dt, speed, ETA. On a terminal
/// (tty) it rewrites itself in place until the last one.
void print_progress(const Simulation& sim, const CaseConfig& cfg, double wall,
                    long long particle_steps, bool tty, bool last);

/// The closing line of a completed run: wall time, speed, peak density error, particles lost
/// and where the results are.
void print_done(const Simulation& sim, double wall, long long particle_steps,
                const std::string& out_dir);

}  // namespace wcmps
