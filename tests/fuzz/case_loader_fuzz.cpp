// SPDX-License-Identifier: MIT
// libFuzzer target for the case-file loader and the --set parser (issue 7). An input is a case
// file, optionally preceded by lines "--set KEY=VALUE" that are applied as overrides. Every
// input must either load or be rejected with a CaseError: any other exception, a crash, a hang
// (libFuzzer -timeout) or unbounded memory (-rss_limit_mb) is a finding.
#include "engine/case/loader.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view in(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> sets;
    while (in.substr(0, 6) == "--set ") {
        const std::size_t eol = in.find('\n');
        sets.emplace_back(in.substr(6, eol == std::string_view::npos ? in.size() - 6 : eol - 6));
        in = eol == std::string_view::npos ? std::string_view{} : in.substr(eol + 1);
    }
    try {
        const wcmps::CaseConfig c = wcmps::load_case_text(in, "<fuzz>", ".", sets);
        // A loaded case must be printable and load again to the same text (the resolved
        // case written into every output folder is re-read by --restart).
        const wcmps::CaseConfig again = wcmps::load_case_text(c.toml_text, "<fuzz again>", ".");
        if (again.toml_text != c.toml_text) __builtin_trap();
        (void)wcmps::restart_signature(c);
    } catch (const wcmps::CaseError&) {
        // rejected with a message: fine
    }
    return 0;
}
