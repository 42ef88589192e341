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
#include <string>
#include <string_view>

namespace wcmps {

/// Point: [x, y]; Points: [[x, y], ...]; PointLists: [[[x, y], ...], ...]; TextList: ["a", ...].
enum class KeyType {
    Number,
    Integer,
    Boolean,
    Text,
    NumberList,
    Point,
    Points,
    PointLists,
    TextList
};

/// Whether a key of this type is written as a TOML array.
constexpr bool is_list_type(KeyType t) {
    return t == KeyType::NumberList || t == KeyType::Point || t == KeyType::Points ||
           t == KeyType::PointLists || t == KeyType::TextList;
}

struct KeySpec {
    std::string_view path;
    KeyType type;
    std::string_view unit;  ///< SI unit, "1" for dimensionless, "l0" for multiples of spacing
    std::string_view def;   ///< default as TOML literal; "" = required; "-" = optional, no default
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_open = false;  ///< min excluded
    /// For strings: the allowed values (empty: any), from the key's {name, value} table in
    /// case_config.hpp (or the preset files, for remedies.preset).
    std::span<const std::string_view> choices;
    std::string_view doc;
};

std::span<const KeySpec> case_schema();

/// Which probe kinds use a key `probes.<name>.<key>` (from engine/analysis/probes.cpp, run.cpp and
/// tools/plot_run.py). The loader requires the key for the kinds in `required`, fills its
/// schema default for those in `optional`, and refuses it, like an unknown key, for every other
/// kind: a key that would have no effect is a mistake the user should hear of. The key table
/// (--list-keys, cases/README.md) is generated from the same rows. `kind` itself has no row.
struct ProbeKeyUse {
    std::string_view key;       ///< leaf name, e.g. "x"
    std::string_view required;  ///< kinds that need it, "a|b" ("" none)
    std::string_view optional;  ///< kinds that take it when given, "a|b" ("" none)
    /// Used only with a CSV reference (probes.<name>.reference naming a file): the scales of
    /// its columns.
    bool csv_reference_only = false;
};

std::span<const ProbeKeyUse> probe_key_uses();

/// The row of probes.<name>.`key`, or nullptr (kind, or not a probe key).
const ProbeKeyUse* probe_key_use(std::string_view key);

/// Whether `kind` is one of the '|'-separated `kinds`.
bool kind_in(std::string_view kinds, std::string_view kind);

/// The '|'-separated `kinds` as "a, b and c" (for messages and the key table).
std::string kind_list(std::string_view kinds);

/// The schema as a Markdown table (cases/README.md; `--list-keys=markdown`).
std::string schema_markdown();

/// The schema as plain text for a terminal (`--list-keys`).
std::string schema_text();

}  // namespace wcmps
