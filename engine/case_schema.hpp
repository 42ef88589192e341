// SPDX-License-Identifier: MIT
/// \file
/// \brief The schema of case files: every key with its type, unit, default, range and meaning.
///
/// This table is the single source of truth: the loader validates against it (an unknown or
/// mistyped key is an error), fills the defaults from it, and `--list-keys` / cases/README.md
/// document it. A `*` segment stands for a user-chosen name (`water.<name>`, `probes.<name>`).
#pragma once

#include <limits>
#include <span>
#include <string_view>

namespace wcmps {

enum class KeyType { Number, Integer, Boolean, Text, NumberList };

struct KeySpec {
    std::string_view path;
    KeyType type;
    std::string_view unit;  ///< SI unit, "1" for dimensionless, "l0" for multiples of spacing
    std::string_view def;   ///< default as TOML literal; "" = required; "-" = optional, no default
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_open = false;     ///< min excluded
    std::string_view choices;  ///< for strings: "a|b|c" ("" = any)
    std::string_view doc;
};

std::span<const KeySpec> case_schema();

/// The schema as a Markdown table (for cases/README.md and --list-keys).
std::string schema_markdown();

}  // namespace wcmps
