// SPDX-License-Identifier: MIT
#include "engine/io/profile_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wcmps {

namespace {
/// The fields of a row: split at commas and blanks, empty fields dropped.
std::vector<std::string> fields_of(std::string line) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    std::vector<std::string> out;
    for (std::string f; ss >> f;)
        out.push_back(f);
    return out;
}

/// The number a field holds exactly (the whole field), or false.
bool number_of(const std::string& f, double& v) {
    errno = 0;
    char* end = nullptr;
    v = std::strtod(f.c_str(), &end);
    return end != f.c_str() && *end == '\0' && errno == 0 && std::isfinite(v);
}
}  // namespace

std::vector<std::array<double, 2>> read_profile(const std::string& path, int sorted) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the profile");
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty (no header line)");
    std::vector<std::array<double, 2>> pts;
    const char* axis = sorted == 0 ? "x" : "y";
    for (int lineno = 2; std::getline(in, line); ++lineno) {
        if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
        const auto f = fields_of(line);
        if (f.empty()) continue;
        const std::string where = path + ":" + std::to_string(lineno) + ": ";
        std::array<double, 2> p{};
        if (f.size() != 2 || !number_of(f[0], p[0]) || !number_of(f[1], p[1]))
            throw std::runtime_error(where + "expected two numbers x_m, y_m, got '" +
                                     line.substr(0, 60) + "'");
        if (!pts.empty() && !(p[sorted] > pts.back()[sorted])) {
            std::ostringstream os;
            os << where << axis << " = " << p[sorted]
               << " does not increase (the row before: " << pts.back()[sorted]
               << "); a profile must be sorted by " << axis << ", increasing strictly";
            throw std::runtime_error(os.str());
        }
        pts.push_back(p);
    }
    if (pts.size() < 2)
        throw std::runtime_error(path + ": " + std::to_string(pts.size()) +
                                 " point(s) after the header; a profile needs at least two");
    return pts;
}

}  // namespace wcmps
