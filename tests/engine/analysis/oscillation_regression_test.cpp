// SPDX-License-Identifier: MIT
// Regression tests on the pressure-oscillation statistics (issue 4): a still tank and a coarse
// Zhou dam break at two sound speeds. They assert (a) the ordering the physics implies, (b) each
// statistic within a band around the baseline recorded in tests/baselines/oscillation.json,
// (c) that the low-passed wall pressure still meets the experiment's first impact peak, (d) the
// energy budget, (e) that the quietest remedy so far stays a third as noisy with that peak,
// (f) that the balanced remedy stays a third as noisy with that peak, H1 and H2 kept, and (g)
// the same for the Zhou case's default, the quiet preset.
//
// Record the baselines (after a deliberate change of the scheme, stating why in the commit):
//   WCMPS_RECORD=1 build/release/tests/test_engine_analysis_oscillation_regression
#include "engine/case/loader.hpp"
#include "engine/driver/run.hpp"
#include "tests/support/cases.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace wcmps {

namespace {
const std::string kBaselines = std::string(WCMPS_SOURCE_DIR) + "/tests/baselines/oscillation.json";

/// The shared still tank (tests/support/cases.hpp; plain WC-MPS, as the baseline was recorded) run
/// to 1.5 s, with a wall-pressure probe near its bottom and the hydrostatic statistics over 0.5-1.5
/// s.
const std::string kStill = test::kStillTankPlain + R"(
[output]
snapshot_interval = 0.1
[oscillation]
hydrostatic = true
window = [0.5, 1.5]
[probes.bottom]
kind = "wall_pressure"
wall = "left"
y = 0.03
diameter = 0.04
)";

nlohmann::json run(const CaseConfig& c, const std::string& tag) {
    const fs::path out = wcmps::test::scratch_root("wcmps_osc") / tag;
    RunOptions o;
    o.out_dir = out.string();
    o.quiet = true;
    EXPECT_EQ(run_case(c, o).exit_code, kExitOk);
    std::ifstream in(out / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    return nlohmann::json::parse(ss.str());
}

double stat(const nlohmann::json& s, const std::string& probe, double fc, const std::string& key) {
    for (const auto& e : s["oscillation"]["signals"][probe]["stats"])
        if (e["fc_hz"].get<double>() == fc) return e[key].get<double>();
    ADD_FAILURE() << "no statistic " << key << " at " << fc << " Hz";
    return 0;
}

/// The statistics of one run, by name.
std::map<std::string, double> stats(const nlohmann::json& s, const std::string& probe) {
    std::map<std::string, double> m;
    for (const double fc : {10.0, 50.0}) {
        const std::string f = fc == 10.0 ? "10" : "50";
        m["noise_rms_" + f] = stat(s, probe, fc, "noise_rms");
        m["hf_fraction_" + f] = stat(s, probe, fc, "hf_fraction");
        m["tv_ratio_" + f] = stat(s, probe, fc, "tv_ratio");
    }
    m["spatial_noise"] = s["oscillation"]["spatial_noise"]["mean"].get<double>();
    // Mechanical energy lost by the fluid over the run (summary "energy"): the noise remedies
    // must damp the noise, not the flow.
    m["energy_lost"] = s["energy"]["lost_fraction"].get<double>();
    if (s["oscillation"].contains("hydrostatic_departure"))
        m["hydrostatic_departure"] =
            s["oscillation"]["hydrostatic_departure"]["mean"].get<double>();
    return m;
}

struct Runs {
    std::map<std::string, std::map<std::string, double>> values;
    /// The c0 = 35 m/s run and four more with c0 = 35 +- 1e-4, +- 2e-4 m/s: the same physics
    /// with other rounding, for the first-peak check (c), whose single-run value scatters.
    std::vector<nlohmann::json> zhou35;
    /// The same five c0 = 35 m/s runs with the quietest remedy that keeps H1 and the first
    /// peak (docs/notebook/2026-12-13-oscillations.md, "Continuity PND with particle shifting"),
    /// for check (e).
    std::vector<nlohmann::json> remedy35;
    /// The same five with the balanced remedy (docs/notebook/2026-12-13-oscillations.md, "The
    /// walls' own delta and the time step"), for check (f).
    std::vector<nlohmann::json> balanced35;
    /// The same five with the Zhou case as shipped, remedies.preset = "quiet"
    /// (docs/notebook/2026-12-13-oscillations.md, "The quiet preset"), for check (g).
    std::vector<nlohmann::json> quiet35;
    Runs() {
        const std::string zhou = std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml";
        for (const std::string c0 : {"20", "35", "35.0001", "34.9999", "35.0002", "34.9998"}) {
            // The case runs the engine's default, the quiet preset: plain WC-MPS is asked for.
            // At the paper's Courant number 0.25 (the case ships 0.6 for the quiet preset).
            std::vector<std::string> keys{"particles.spacing=0.02", "time.end=1.2",
                                          "eos.sound_speed=" + c0, "remedies.preset=none",
                                          "time.courant=0.25"};
            const auto s = run(load_case_file(zhou, keys), "zhou_c0_" + c0);
            if (c0 == "20" || c0 == "35") values["zhou_c0_" + c0] = stats(s, "P");
            if (c0 == "20") continue;
            zhou35.push_back(s);
            auto balanced = keys;
            keys.insert(keys.end(), {"remedies.pnd=continuity", "remedies.pnd_walls=true",
                                     "remedies.pnd_diffusion=1", "remedies.shifting=2"});
            remedy35.push_back(run(load_case_file(zhou, keys), "remedy_c0_" + c0));
            balanced.insert(balanced.end(),
                            {"remedies.pnd=continuity", "remedies.pnd_walls=true",
                             "remedies.pnd_diffusion=0.6", "remedies.pnd_diffusion_walls=1",
                             "remedies.shifting=2", "remedies.corrected_gradient=true"});
            balanced35.push_back(run(load_case_file(zhou, balanced), "balanced_c0_" + c0));
            // The case as shipped (the default quiet preset), at the same resolution and c0.
            quiet35.push_back(run(load_case_file(zhou, {"particles.spacing=0.02", "time.end=1.2",
                                                        "eos.sound_speed=" + c0}),
                                  "quiet_c0_" + c0));
        }
        values["still_tank"] =
            stats(run(load_case_text(kStill, "still", ".", {"time.end=1.5"}), "still"), "bottom");
    }
};
/// Sums over a set of runs of the measures checks (e) to (g) compare: the noise at 10 Hz, the
/// first-peak error and the H1 and H2 RMSE.
struct Sums {
    double noise = 0, peak = 0, h1 = 0, h2 = 0;
};
Sums sums(const std::vector<nlohmann::json>& set) {
    Sums m;
    for (const auto& s : set) {
        m.noise += stat(s, "P", 10, "noise_rms");
        m.peak += s["errors"]["P"]["first_peak_error_rel"].get<double>();
        m.h1 += s["errors"]["H1"]["rmse"].get<double>();
        m.h2 += s["errors"]["H2"]["rmse"].get<double>();
    }
    return m;
}

const Runs& runs() {
    static const Runs r;
    return r;
}
}  // namespace

// One test (one process) for the five checks: the runs are shared.
TEST(OscillationRegression, OrderingBaselinesFirstPeakEnergyAndTheCure) {
    const auto& v = runs().values;
    // (a) Ordering. Noise falls with the sound speed (the reference paper's finding, measured
    // in the sound-speed study): the acoustic rings of an impact carry pressure ~ rho0 c0 u. A
    // still tank without impact is far quieter than a dam break at the same resolution.
    EXPECT_GT(v.at("zhou_c0_35").at("noise_rms_10"), v.at("zhou_c0_20").at("noise_rms_10"));
    EXPECT_GT(v.at("zhou_c0_35").at("spatial_noise"), v.at("zhou_c0_20").at("spatial_noise"));
    EXPECT_LT(v.at("still_tank").at("noise_rms_10"), v.at("zhou_c0_20").at("noise_rms_10"));
    // Filtering less (50 Hz) leaves less above the cut-off.
    for (const auto& [name, m] : v)
        EXPECT_LE(m.at("noise_rms_50"), m.at("noise_rms_10")) << name;

    // (b) Each statistic in [0.6, 1.5] x its recorded baseline: a change of the scheme that
    // doubles (or halves) the noise fails. The runs are deterministic (thread-count
    // independent), so the band only has to absorb compiler differences.
    if (std::getenv("WCMPS_RECORD")) {
        nlohmann::json j;
        j["command"] =
            "WCMPS_RECORD=1 build/release/tests/test_engine_analysis_oscillation_regression";
        j["runs"] = v;
        std::ofstream(kBaselines) << j.dump(2) << "\n";
        std::cout << "baselines recorded in " << kBaselines << "\n";
    }
    std::ifstream in(kBaselines);
    ASSERT_TRUE(in) << "missing " << kBaselines;
    std::stringstream ss;
    ss << in.rdbuf();
    const auto base = nlohmann::json::parse(ss.str())["runs"];
    for (const auto& [run, m] : v)
        for (const auto& [key, value] : m) {
            const double b = base.at(run).at(key).get<double>();
            EXPECT_GT(value, 0.6 * b) << run << " " << key << " fell from " << b << " to " << value;
            EXPECT_LT(value, 1.5 * b) << run << " " << key << " rose from " << b << " to " << value;
        }

    // (c) Noise is not cured by killing the signal: the 20 Hz low-passed wall pressure meets
    // the experiment's first impact peak (4.0 kPa), and its rise to 30 % of the peak comes
    // within 0.15 s of the experiment's, on the mean of the five c0 = 35 m/s runs. A single
    // coarse run is no measure of it: at l0 = 0.02 m (the 90 mm sensor spans 4.5 spacings) the
    // peak is a few particle impacts, and the five runs give -0.35 to -0.62 (the same run with
    // snapshots off -0.41 or -0.68, by the code before and after the nu_t-gradient change of
    // 2026-12-13). Measured: mean -0.477 (standard error 0.059; -0.467 with
    // sps.nut_gradient = "all"), arrival +0.078 s (the coarse front is slower). A signal damped
    // to a third of the noise (remedies.artificial_viscosity = 0.2, pressure_smoothing = 0.5)
    // gives -0.695 +- 0.003 on the same five runs. The bound, 0.62, is 2.4 standard errors
    // above plain and 0.075 below that damped signal.
    double peak = 0, arrival = 0;
    for (const auto& s : runs().zhou35) {
        peak += s["errors"]["P"]["first_peak_error_rel"].get<double>();
        arrival += s["errors"]["P"]["arrival_error_s"].get<double>();
    }
    peak /= static_cast<double>(runs().zhou35.size());
    arrival /= static_cast<double>(runs().zhou35.size());
    EXPECT_LT(std::abs(peak), 0.62);
    EXPECT_LT(std::abs(arrival), 0.15);

    // (d) Energy. Nothing does work on the fluid, so it can only lose mechanical energy. The
    // still tank (H = 0.3 m, c0 = 20 m/s) may lose at most what a column released from an
    // uncompressed lattice gives up as it settles: its particles sink by (g/c0^2)(H y - y^2/2),
    // on average (g/c0^2) H^2/3 against a mean height H/2, a fraction (2/3) g H / c0^2 = 0.0049
    // (measured 0.00105: it starts near the hydrostatic state). The dam break must lose some
    // (impact, breaking, viscosity): measured 0.118 of 2113 J/m to t = 1.2 s at c0 = 35 m/s.
    const double g = 9.81, H = 0.3, c0 = 20;
    EXPECT_GT(v.at("still_tank").at("energy_lost"), -1e-4);
    EXPECT_LT(v.at("still_tank").at("energy_lost"), 2.0 / 3.0 * g * H / (c0 * c0));
    for (const char* z : {"zhou_c0_20", "zhou_c0_35"})
        EXPECT_GT(v.at(z).at("energy_lost"), 0.0) << z;

    // (e) The cure, on the same five runs: the continuity PND over fluid and wall layers
    // (diffusion 1) with shifting 2 must stay at most a third as noisy as plain WC-MPS (the
    // issue's goal) at 10 Hz, on the mean of the five, and keep the first peak within the bound
    // of (c). Measured: noise 0.062-0.080 against plain's 0.295-0.356 (4.6x on the means),
    // first peak -0.361 (standard error 0.036) against plain's -0.477, arrival +0.059 s. The
    // bound fails if the remedy stops quieting (plain's noise is 3x the bound; without the PND
    // diffusion the noise is 4x plain's: 0.53 against 0.12 at l0 = 0.01 m,
    // docs/notebook/2026-12-13-oscillations.md) or if it quiets by damping (the damped signal of
    // (c), -0.695, fails the first-peak bound).
    const Sums plain = sums(runs().zhou35), remedy = sums(runs().remedy35);
    EXPECT_LT(remedy.noise, plain.noise / 3);
    EXPECT_LT(std::abs(remedy.peak / static_cast<double>(runs().remedy35.size())), 0.62);

    // (f) The balanced remedy (continuity 0.6, the walls' delta 1 + shifting 2 + corrected
    // gradient), which at l0 = 0.01 m wins on noise and on every accuracy measure against
    // plain in an ensemble (docs/oscillations.md), on the same five runs: a third of plain's noise
    // at 10 Hz (measured 0.065-0.084 against 0.295-0.356, 4.1x on the means: a doubling fails), a
    // first peak no lower than plain's (measured -0.285, standard error 0.036, against -0.477,
    // 0.058), and H1 and H2 no worse than plain's within 10 % (measured 0.0148 / 0.0197 m against
    // 0.0153 / 0.0201, standard errors 0.0005 / 0.0003: the margin is two of them on H1; to
    // t = 1.2 s the depths hold the surge, not the reflected bore).
    const Sums bal = sums(runs().balanced35);
    EXPECT_LT(bal.noise, plain.noise / 3);
    EXPECT_LE(std::abs(bal.peak), std::abs(plain.peak));
    EXPECT_LT(bal.h1, 1.1 * plain.h1);
    EXPECT_LT(bal.h2, 1.1 * plain.h2);

    // (g) The Zhou case's default, the quiet preset (the balanced remedy with the corrected
    // gradient where det M > 0.9 of its lattice value, over the symmetric gradient), which at
    // l0 = 0.01 m has 3.0x less noise than plain and smaller H1, H2, first-peak and pressure
    // errors on ten runs (docs/oscillations.md), on the same five coarse runs: a third of plain's
    // noise at 10 Hz (measured 0.0756 against 0.320 on the means, 4.2x; 0.069-0.092 per run with
    // snapshots off), a first peak no lower than plain's (measured -0.260 against -0.477), and
    // H1 and H2 no worse than plain's (measured 0.0142 / 0.0180 m against 0.0153 / 0.0201: a
    // margin of 7 and 10 %). A preset that stops quieting, damps the impact or slows the surge
    // fails.
    const Sums q = sums(runs().quiet35);
    std::cout << "quiet preset, sums of five: noise " << q.noise << " (plain " << plain.noise
              << "), first peak " << q.peak << " (" << plain.peak << "), H1 " << q.h1 << " ("
              << plain.h1 << "), H2 " << q.h2 << " (" << plain.h2 << ")\n";
    EXPECT_LT(q.noise, plain.noise / 3);
    EXPECT_LE(std::abs(q.peak), std::abs(plain.peak));
    EXPECT_LE(q.h1, plain.h1);
    EXPECT_LE(q.h2, plain.h2);
}

}  // namespace wcmps
