// SPDX-License-Identifier: MIT
/// \file
/// \brief The presets of remedies.preset: the files cases/presets/<name>.toml, embedded into the
/// binaries at build time (cmake/wcmps_presets.cmake), so that they work from any folder. The
/// loader merges the named file under the case file and --set (a key the case or --set sets
/// wins), for solver.method = "wcmps" only (engine/case/presets.cpp).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace wcmps {

/// The values remedies.preset takes: "none" (no preset), then the preset files' names.
std::span<const std::string_view> preset_choices();

/// The text of the preset file `name`, or nothing ("none" and unknown names).
std::optional<std::string_view> preset_text(std::string_view name);

}  // namespace wcmps
