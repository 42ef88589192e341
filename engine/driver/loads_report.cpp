// SPDX-License-Identifier: MIT
#include "engine/driver/loads_report.hpp"

#include <string>

namespace wcmps {

nlohmann::json loads_json(const ProbeSet& probes, const std::vector<std::vector<Real>>& rows) {
    using nlohmann::json;
    json out = json::object();
    if (rows.empty()) return nullptr;
    const std::size_t first = 1 + probes.series().size();
    const char* names[] = {"Fx_N_per_m", "Fy_N_per_m", "Mz_Nm_per_m"};
    for (std::size_t k = 0; k < probes.loaded().size(); ++k) {
        const BodyInfo& b = probes.loaded()[k];
        json body = {{"about_m", {b.about[0], b.about[1]}}, {"body", b.id}};
        for (std::size_t q = 0; q < 3; ++q) {
            const std::size_t col = first + 3 * k + q;
            std::size_t lo = 0, hi = 0;
            double sum = 0;
            for (std::size_t r = 0; r < rows.size(); ++r) {
                sum += rows[r][col];
                if (rows[r][col] < rows[lo][col]) lo = r;
                if (rows[r][col] > rows[hi][col]) hi = r;
            }
            body[names[q]] = {{"min", rows[lo][col]},
                              {"t_min_s", rows[lo][0]},
                              {"max", rows[hi][col]},
                              {"t_max_s", rows[hi][0]},
                              {"mean", sum / static_cast<double>(rows.size())},
                              {"final", rows.back()[col]}};
        }
        out[b.name] = body;
    }
    return out;
}

}  // namespace wcmps
