// SPDX-License-Identifier: MIT
/// \file
/// \brief A scene's preview (`--preview`): its particles, bodies, sensors, gauges and loads as
/// data for a picture, written before anything runs into `<out>.preview/` (its own folder,
/// under the output folder's rule: only a preview folder of the program's is ever replaced).
#pragma once

#include "engine/case/config.hpp"

#include <filesystem>
#include <string>

namespace wcmps {

/// What a preview wrote and counted.
struct PreviewResult {
    std::filesystem::path dir;  ///< `<out>.preview`
    std::string counts;         ///< one line: the particles by kind, the bodies, the probes
};

/// Builds the scene of `cfg` (checking its resources first, as a run does) and writes
/// `<out_dir>.preview/particles.csv` (x_m, y_m, kind, body) and `scene.json` (the tank, the
/// bodies with their centroids and moment points, each probe's place: a gauge's x, a
/// sensor's face point and normal; the counts) for tools/preview_scene.py, which draws
/// `scene.png` there. Throws OutputRefused, OutputError, CaseError as run_case does.
PreviewResult write_preview(const CaseConfig& cfg, const std::string& out_dir);

}  // namespace wcmps
