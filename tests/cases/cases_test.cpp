// SPDX-License-Identifier: MIT
// The four validation cases at coarse resolution, each in a few seconds (issue 3). Each bound is
// 1.5 x the error measured when the bound was set (so that a change that doubles an error
// fails), below a ceiling from the physics, stated with it. The full resolutions and the report:
// tools/run_validation.sh (ctest label `validation`).
#include "engine/case/loader.hpp"
#include "engine/driver/run.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace wcmps {

namespace {
std::string case_file(const std::string& rel) {
    return std::string(WCMPS_SOURCE_DIR) + "/cases/" + rel;
}

/// Run a case into a scratch folder and return its summary.json.
nlohmann::json run(const std::string& file, const std::vector<std::string>& sets,
                   const std::string& tag) {
    const CaseConfig c = load_case_file(file, sets);
    const fs::path out = wcmps::test::scratch_root("wcmps_cases") / tag;
    RunOptions o;
    o.out_dir = out.string();
    o.quiet = true;
    const RunResult r = run_case(c, o);
    EXPECT_EQ(r.exit_code, kExitOk) << r.message;
    std::ifstream in(out / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    return nlohmann::json::parse(ss.str());
}

/// The column of probes.csv as (t_s, value) rows.
std::vector<std::pair<double, double>> series(const std::string& dir, const std::string& column) {
    std::ifstream in(fs::path(dir) / "probes.csv");
    std::string header, line, cell;
    std::getline(in, header);
    std::size_t col = 0, k = 0;
    bool found = false;
    for (std::stringstream a(header); std::getline(a, cell, ','); ++k)
        if (cell == column) col = k, found = true;
    if (!found) ADD_FAILURE() << "no column " << column;
    std::vector<std::pair<double, double>> out;
    while (found && std::getline(in, line)) {
        std::vector<std::string> v;
        for (std::stringstream b(line); std::getline(b, cell, ',');)
            v.push_back(cell);
        out.emplace_back(std::stod(v[0]), std::stod(v[col]));
    }
    return out;
}

}  // namespace

// a/l0 = 20 (400 particles in the column). Measured: front RMSE 0.0169 m (0.30 a: the
// simulated front runs ahead of the experiment's, as every model without the gate opening
// does), residual height 0.00106 m (0.019 a).
TEST(MartinMoyce1952, CoarseFrontAndResidualHeight) {
    const auto s =
        run(case_file("martin_moyce_1952/case.toml"), {"particles.spacing=0.0028575"}, "mm");
    const auto& e = s["errors"];
    EXPECT_EQ(e["front"]["points"], 20);
    EXPECT_LT(e["front"]["rmse"].get<double>(), 0.025);    // ceiling: 0.5 a
    EXPECT_LT(e["height"]["rmse"].get<double>(), 0.0016);  // ceiling: 0.05 a
    EXPECT_LT(std::abs(e["front"]["arrival_error_s"].get<double>()), 0.02);
}

// l0 = 0.02 m to t = 1 s (the first impact). Measured: H1 0.0159 m, H2 0.0205 m, wall
// pressure 1532 Pa low-passed (26 % of rho0 g H: the WC-MPS noise and a coarse l0 against a
// 90 mm sensor), first impact within 0.10 s. Ceilings: a tenth of H for the depths.
TEST(Zhou1999, CoarseGaugesAndWallPressure) {
    const auto s =
        run(case_file("zhou_1999/case.toml"), {"particles.spacing=0.02", "time.end=1.0"}, "zhou");
    const auto& e = s["errors"];
    EXPECT_LT(e["H1"]["rmse"].get<double>(), 0.024);
    EXPECT_LT(e["H2"]["rmse"].get<double>(), 0.031);
    EXPECT_LT(e["P"]["rmse_lowpass"].get<double>(), 2300.0);
    EXPECT_LT(std::abs(e["H2"]["arrival_error_s"].get<double>()), 0.03);
    EXPECT_LT(std::abs(e["P"]["arrival_error_s"].get<double>()), 0.16);
    EXPECT_EQ(s["run"]["particles_lost"], 0);
}

// l0 = 0.02 m to t = 1 s, against Ritter where it holds, with the case's quiet preset. Six runs
// with c0 + 0, 1e-4 ... 5e-4 m/s (other rounding) measured: surface 0.0153 (0.0148-0.0156) m
// and 0.0122 (0.0119-0.0124) m at 0.5 and 1 s; velocity 0.168 (0.165-0.170) m/s at 0.5 s (a
// 0.25 m column of 13 layers: the first 0.5 s are far from shallow water, cases/larocque_2013
// cases/larocque_2013/README.md, "Why the velocity departs from Ritter") and 0.054 (0.040-0.077)
// m/s at 1 s, where the profile has 3-5 layers and scatters. Plain WC-MPS (remedies.preset = none)
// in the same six: 0.0165 / 0.0125 m, 0.127 / 0.094 (0.080-0.113) m/s. Ceiling for the surface: 0.1
// H. The bounds are those set for plain (1.5x its errors), which the preset's runs keep with margin
// except the velocity at 0.5 s (0.18 against at most 0.170, steady to 3 %): a doubled error
// fails each of them (0.105 at 1 s is below twice the six runs' mean, 0.108).
TEST(LaRocque2013, CoarseSurfaceAndVelocityAgainstRitter) {
    const auto s = run(case_file("larocque_2013/case.toml"),
                       {"particles.spacing=0.02", "time.end=1.0", "probes.surface.times=[0.5, 1.0]",
                        "probes.velocity.times=[0.5, 1.0]"},
                       "larocque");
    const auto& sf = s["errors"]["surface"]["times"];
    const auto& vl = s["errors"]["velocity"]["times"];
    ASSERT_EQ(sf.size(), 2u);
    EXPECT_EQ(s["errors"]["surface"]["solution"], "Ritter 1892");
    EXPECT_LT(sf[0]["rmse"].get<double>(), 0.025);
    EXPECT_LT(sf[1]["rmse"].get<double>(), 0.019);
    EXPECT_LT(vl[0]["rmse"].get<double>(), 0.18);
    EXPECT_LT(vl[1]["rmse"].get<double>(), 0.105);
    EXPECT_TRUE(s["derived"]["tank_truncated"].get<bool>());
}

// l0 = 0.01 m (a 4-layer downstream film) to t = 0.8 s, with the lifting gate and with the gate
// removed at once. Measured bore RMSE against Stoker: 0.0427 m (gate), 0.0307 m (instant);
// surface 0.0089 / 0.0057 m (gate), plain WC-MPS.
TEST(Janosi2004, CoarseBoreAgainstStoker) {
    const std::vector<std::string> base{"particles.spacing=0.01", "time.end=0.8",
                                        "probes.surface.times=[0.4, 0.8]"};
    auto with = base;
    with.push_back("gate.instant=true");
    const auto g = run(case_file("janosi_2004/case.toml"), base, "janosi_gate");
    const auto i = run(case_file("janosi_2004/case.toml"), with, "janosi_instant");
    EXPECT_EQ(g["errors"]["bore"]["solution"], "Stoker 1957");
    EXPECT_LT(g["errors"]["bore"]["rmse"].get<double>(), 0.064);  // ceiling: 0.5 h0
    EXPECT_LT(i["errors"]["bore"]["rmse"].get<double>(), 0.046);
    EXPECT_LT(g["errors"]["surface"]["times"][0]["rmse"].get<double>(), 0.0134);
    EXPECT_LT(g["errors"]["surface"]["times"][1]["rmse"].get<double>(), 0.0086);
    EXPECT_GT(g["particles"]["gate"].get<int>(), 0);
    EXPECT_EQ(i["particles"]["gate"].get<int>(), g["particles"]["gate"].get<int>());
}

// The lifting gate must delay the bore: behind the instant one on average over 0.2-0.5 s (the
// same sample times in both runs), at the validation's l0 = 0.005 m. Measured (quiet preset):
// -20.7 mm, 4 spacings, with the gate's wall layer all round (method.md §7.2), -20.9 mm with the
// wall layer on its two faces only as before scenes. At l0 = 0.01 m the delay is within half a
// spacing and the two bores cross from 0.6 s on (mean over 0.2-0.8 s: -4.5 mm before, +0.35 mm
// with the wall layer all round; at 0.005 m -12.1 and -14.0 mm): no measure of it.
TEST(Janosi2004, TheLiftingGateDelaysTheBore) {
    const std::vector<std::string> base{"particles.spacing=0.005", "time.end=0.5",
                                        "probes.surface.times=[0.4]"};
    auto with = base;
    with.push_back("gate.instant=true");
    run(case_file("janosi_2004/case.toml"), base, "janosi_gate_fine");
    run(case_file("janosi_2004/case.toml"), with, "janosi_instant_fine");
    const std::string root = wcmps::test::scratch_root("wcmps_cases").string();
    const auto gb = series(root + "/janosi_gate_fine", "bore_x_m");
    const auto ib = series(root + "/janosi_instant_fine", "bore_x_m");
    ASSERT_EQ(gb.size(), ib.size());
    double lag = 0;
    int samples = 0;
    for (std::size_t k = 0; k < gb.size(); ++k) {
        if (gb[k].first < 0.2) continue;
        lag += gb[k].second - ib[k].second;
        ++samples;
    }
    ASSERT_GT(samples, 1000);
    EXPECT_LT(lag / samples, -2 * 0.005);  // at least two spacings behind
}

TEST(CasesReadme, ListsEveryCaseFolder) {
    // cases/README.md's table of folders names every folder of cases/ that holds a case file.
    std::ifstream in(case_file("README.md"));
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    int folders = 0;
    for (const auto& e : fs::directory_iterator(case_file(""))) {
        if (!e.is_directory()) continue;
        bool has_case = false;
        for (const auto& f : fs::directory_iterator(e.path()))
            has_case = has_case || f.path().extension() == ".toml";
        if (!has_case) continue;
        ++folders;
        const std::string name = e.path().filename().string();
        EXPECT_NE(text.find("| [" + name + "]("), std::string::npos) << name;
    }
    EXPECT_GE(folders, 5);
}

}  // namespace wcmps
