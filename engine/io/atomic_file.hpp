// SPDX-License-Identifier: MIT
/// \file
/// \brief Writing the files of a run: the error every writer throws when the disk refuses
/// (OutputError), and the write that never leaves a truncated file under the final name. The
/// rule of what a run may replace is the driver's (engine/driver/output_folder.hpp).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace wcmps {

/// A file or folder could not be written (exit status 4); the message names the path and the
/// system error.
struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// `message` + ": " + the system's text for `ec`, as an OutputError.
[[noreturn]] void throw_output_error(const std::string& message, const std::error_code& ec);

/// Writes `text` to `path` under a temporary name and renames it, so that a killed run never
/// leaves a truncated file under the final name. Throws OutputError.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace wcmps
