// SPDX-License-Identifier: MIT
/// \file
/// \brief The shared command line of the apps: --case, --set, --out, --quiet, --no-plots,
/// --list-keys, --print-case. Each app only names its embedded default case.
#pragma once

namespace wcmps::app {

struct AppInfo {
    const char* name;          ///< executable name
    const char* description;   ///< one line for --help
    const char* default_name;  ///< embedded case name
    const char* default_dir;   ///< its folder (reference data)
    const char* default_text;  ///< its TOML text
};

/// Parse the command line, run the case, draw the plots. Returns the process exit status:
/// 0 success, 2 bad input (command line or case), 3 the run stopped (blow-up, escape),
/// 4 the results could not be written.
int app_main(const AppInfo& info, int argc, char** argv);

}  // namespace wcmps::app
