// SPDX-License-Identifier: MIT
#include "engine/driver/preview.hpp"

#include "engine/driver/output_folder.hpp"
#include "engine/driver/resources.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

namespace wcmps {

namespace {
/// The places of the probes: a gauge's x, a wall sensor's face point and outward normal.
nlohmann::json probes_json(const CaseConfig& c, const SceneInfo& s) {
    nlohmann::json out = nlohmann::json::array();
    for (const ProbeConfig& p : c.probes) {
        nlohmann::json j{{"name", p.name}, {"kind", std::string(name_of(kProbeKinds, p.kind))}};
        if (p.kind == ProbeKind::Depth || p.kind == ProbeKind::VelocityProfile) {
            j["x_m"] = p.x;
            j["width_m"] = p.width > 0 ? p.width : 4 * c.spacing;
        }
        if (p.kind == ProbeKind::WallPressure) {
            const bool left = p.wall == WallSide::Left;
            j["point_m"] = p.solid.empty() ? nlohmann::json{left ? 0.0 : s.length, p.y}
                                           : nlohmann::json{p.face_point[0], p.face_point[1]};
            j["normal"] = p.solid.empty() ? nlohmann::json{left ? -1.0 : 1.0, 0.0}
                                          : nlohmann::json{p.face_normal[0], p.face_normal[1]};
            j["diameter_m"] = p.diameter;
        }
        if (p.kind == ProbeKind::ColumnHeight) j["x_m"] = p.wall == WallSide::Left ? 0.0 : s.length;
        out.push_back(j);
    }
    return out;
}

/// Sums of the particles' positions per body, for the labels.
nlohmann::json bodies_json(const SceneInfo& s, const ParticleStore& st) {
    nlohmann::json out = nlohmann::json::array();
    for (const BodyInfo& b : s.bodies) {
        double sx = 0, sy = 0, n = 0;
        for (Index i = 0; i < st.size(); ++i)
            if (st.data(IntField::Kind)[i] == kWall && st.data(IntField::Body)[i] == b.id) {
                sx += st.data(RealField::X)[i];
                sy += st.data(RealField::Y)[i];
                n += 1;
            }
        out.push_back({{"name", b.name},
                       {"id", b.id},
                       {"moving", b.moving},
                       {"loads", b.id >= 2},
                       {"moment_about_m", {b.about[0], b.about[1]}},
                       {"label_m", {n > 0 ? sx / n : 0.0, n > 0 ? sy / n : 0.0}}});
    }
    return out;
}
}  // namespace

PreviewResult write_preview(const CaseConfig& cfg, const std::string& out_dir) {
    const ResourceEstimate est = estimate_resources(cfg);
    const ResourceLimits lim =
        resource_limits(cfg, std::filesystem::absolute(out_dir).parent_path());
    check_resources(cfg, est, lim);
    OutputFolder folder(out_dir + ".preview",
                        {{std::filesystem::path(cfg.case_dir), "the case folder"}},
                        "written by wcmps: the preview of case " + cfg.name +
                            " (this folder may be replaced by the next preview into it)\n");
    const Simulation sim(cfg);
    const ParticleStore& st = sim.particles();
    const SceneInfo& s = sim.derived().scene;
    std::ostringstream csv;
    csv << "x_m,y_m,kind,body\n";
    char row[96];
    for (Index i = 0; i < st.size(); ++i) {
        std::snprintf(row, sizeof row, "%.6g,%.6g,%d,%d\n", st.data(RealField::X)[i],
                      st.data(RealField::Y)[i], st.data(IntField::Kind)[i],
                      st.data(IntField::Body)[i]);
        csv << row;
    }
    write_file_atomic(folder.staging() / "particles.csv", csv.str());
    std::ostringstream counts;
    counts << s.n_fluid << " fluid, " << s.n_wall << " wall, " << s.n_dummy << " dummy particles; "
           << s.bodies.size() << (s.bodies.size() == 1 ? " body; " : " bodies; ")
           << cfg.probes.size() << (cfg.probes.size() == 1 ? " probe" : " probes");
    nlohmann::json j{{"case", cfg.name},
                     {"l0_m", cfg.spacing},
                     {"tank_m", {s.length, cfg.tank.height}},
                     {"counts", {{"fluid", s.n_fluid}, {"wall", s.n_wall}, {"dummy", s.n_dummy}}},
                     {"bodies", bodies_json(s, st)},
                     {"probes", probes_json(cfg, s)},
                     {"notes", s.notes},
                     {"truncation_note", s.truncation_note}};
    write_file_atomic(folder.staging() / "scene.json", j.dump(2) + "\n");
    folder.commit();
    return {folder.final_dir(), counts.str()};
}

}  // namespace wcmps
