// SPDX-License-Identifier: MIT
/// \file
/// \brief Reads a TOML case file (plus `--set KEY=VALUE` overrides), validates every key against
/// the schema and returns the typed configuration. Every problem is a CaseError whose message
/// names the key and the problem.
#pragma once

#include "engine/case/config.hpp"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wcmps {

/// A bad case: malformed file, unknown key, wrong type, impossible value. Apps exit with 2.
struct CaseError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Load a case file. `overrides` are "KEY=VALUE" strings; VALUE is read as a TOML value
/// (number, bool, "string") and as a bare string when it is not one.
CaseConfig load_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// Load a case from text; `source` names it in messages, `case_dir` resolves reference files.
CaseConfig load_case_text(std::string_view text, std::string_view source, std::string case_dir,
                          const std::vector<std::string>& overrides = {});

/// The part of a resolved case that a restart must keep (io/checkpoint.hpp): all but the
/// [output], [reference] and [oscillation] tables, case.description and time.end.
std::string restart_signature(const CaseConfig& c);

}  // namespace wcmps
