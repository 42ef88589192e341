// SPDX-License-Identifier: MIT
#include "engine/io/series_csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wcmps::validation {

Series read_reference(const std::string& path, double t_scale, double value_scale, double origin) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::string line;
    std::getline(in, line);  // header
    Series s;
    int lineno = 1;
    double t_prev = 0;
    while (std::getline(in, line)) {
        ++lineno;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string row = line.substr(0, line.find_last_not_of(" \t\r") + 1);
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream ss(line);
        double a = 0, b = 0;
        if (!(ss >> a >> b) || !std::isfinite(a) || !std::isfinite(b))
            throw std::runtime_error(path + ":" + std::to_string(lineno) +
                                     ": expected two numbers (time, value), got '" +
                                     row.substr(0, 60) + "'");
        // Time must increase strictly: the errors interpolate the simulation at these times and
        // find crossings and peaks in row order (digitised curves must be sorted first).
        if (!s.t.empty() && !(a > t_prev)) {
            std::ostringstream os;
            os << path << ":" << lineno << ": time " << a
               << " does not increase (the row before: " << t_prev
               << "); the time column must increase strictly";
            throw std::runtime_error(os.str());
        }
        t_prev = a;
        s.t.push_back(a * t_scale - origin);
        s.v.push_back(b * value_scale);
    }
    if (s.t.size() < 2)
        throw std::runtime_error(path + ": " + std::to_string(s.t.size()) +
                                 " data row(s) after the header; a series needs at least two");
    return s;
}

}  // namespace wcmps::validation
