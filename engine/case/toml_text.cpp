// SPDX-License-Identifier: MIT
// The resolved case as TOML text. toml++ prints a double with 17 significant digits (0.05 as
// 0.050000000000000003); a case is printed here with the shortest text that reads back to the
// same double (std::to_chars), in toml++'s layout (tables in name order, a table's keys before
// its sub-tables).
#include "engine/case/loader_internal.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace wcmps::case_detail {

namespace {

std::string toml_string(std::string_view s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto u = static_cast<unsigned char>(ch);
        switch (ch) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\b':
                out += "\\b";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\f':
                out += "\\f";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                if (u < 0x20 || u == 0x7f) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(u));
                    out += buf;
                } else {
                    out += ch;  // UTF-8 passes as is (toml++ has checked it)
                }
        }
    }
    return out + "\"";
}

std::string toml_key(std::string_view k) {
    const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char ch) {
        return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
               ch == '_' || ch == '-';
    });
    return bare ? std::string(k) : toml_string(k);
}

/// The shortest text that reads back to `v`, as a TOML float (1000 is written 1000.0).
std::string toml_float(double v) {
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v < 0 ? "-inf" : "inf");
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    std::string s(buf.data(), r.ptr);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

std::string toml_value(const toml::node& n) {
    if (const auto* s = n.as_string()) return toml_string(s->get());
    if (const auto* f = n.as_floating_point()) return toml_float(f->get());
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k)
            out += (k ? ", " : "") + toml_value(*a->get(k));
        return out + "]";
    }
    std::ostringstream os;  // no other type passes resolve(); print it as toml++ does
    n.visit([&os](const auto& v) { os << v; });
    return os.str();
}

void format_table(std::ostream& os, const toml::table& t, const std::string& path, bool& first) {
    bool leaves = false, subs = false;
    for (const auto& [k, n] : t)
        (n.is_table() ? subs : leaves) = true;
    if (leaves || (!subs && !path.empty())) {
        if (!first) os << "\n";
        first = false;
        if (!path.empty()) os << "[" << path << "]\n";
        for (const auto& [k, n] : t)
            if (!n.is_table()) os << toml_key(k.str()) << " = " << toml_value(n) << "\n";
    }
    for (const auto& [k, n] : t)
        if (const toml::table* sub = n.as_table())
            format_table(os, *sub,
                         path.empty() ? toml_key(k.str()) : path + "." + toml_key(k.str()), first);
}

}  // namespace

std::string format_case(const toml::table& root) {
    std::ostringstream os;
    bool first = true;
    format_table(os, root, "", first);
    return os.str();
}

}  // namespace wcmps::case_detail
