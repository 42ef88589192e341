// SPDX-License-Identifier: MIT
// Where the methods fail (issue 6): runs just past a limit of the stability maps
// (tools/sweeps/stability_zhou.toml, docs/stability.md) must stop with the right
// diagnosis, and runs just inside it must be stable and accurate. All on the Zhou dam break at
// l0 = 0.02 m, where the maps were drawn.
#include "engine/case/loader.hpp"
#include "engine/driver/run.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"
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
std::string zhou_path() {
    return test::zhou_case_path();
}

std::vector<std::string> coarse(std::vector<std::string> more) {
    // Plain WC-MPS (the Zhou case ships with remedies.preset = "quiet"): the stability maps
    // are those of the paper's scheme.
    std::vector<std::string> s{"particles.spacing=0.02", "output.snapshots=false",
                               "remedies.preset=none"};
    s.insert(s.end(), more.begin(), more.end());
    return s;
}

/// Run the steps of a case until t_end; the failure kind, or "" when it reached the end.
std::string outcome(const CaseConfig& c, Real* t_fail = nullptr) {
    Simulation sim(c);
    try {
        while (sim.time() < c.t_end * (1 - 1e-12))
            sim.step();
    } catch (const SimulationFailure& f) {
        if (t_fail) *t_fail = f.failure().t;
        return f.failure().kind;
    }
    return "";
}

nlohmann::json summary_of(const CaseConfig& c, const std::string& tag) {
    const fs::path out = wcmps::test::scratch_root("wcmps_stab") / tag;
    RunOptions o;
    o.out_dir = out.string();
    o.quiet = true;
    EXPECT_EQ(run_case(c, o).exit_code, kExitOk) << tag;
    std::ifstream in(out / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    return nlohmann::json::parse(ss.str());
}
}  // namespace

TEST(StabilityWcmps, SoundSpeedAtTheFlowSpeedBlowsUpAtTheImpactAndTwiceItIsAccurate) {
    // Map: c0 = 5 m/s (c0 / u_max = 1.0 with u_max = 2 sqrt(g H) = 4.85 m/s) stops at the impact
    // on the right wall (t = 0.66 s at C = 0.25) with a density error; c0 = 10 m/s (2.1 u_max)
    // is stable at every C up to 1. Just inside, to 0.8 s: H1 0.0165 m and H2 0.0219 m against
    // 0.0166 and 0.0212 m at c0 = 35 m/s; the bounds are 1.5x those.
    Real t = 0;
    EXPECT_EQ(
        outcome(load_case_file(zhou_path(), coarse({"eos.sound_speed=5", "time.end=0.8"})), &t),
        "density");
    EXPECT_GT(t, 0.5);  // at the impact, not at the start
    const auto s = summary_of(
        load_case_file(zhou_path(), coarse({"eos.sound_speed=10", "time.end=0.8"})), "c10");
    EXPECT_LT(s["errors"]["H1"]["rmse"].get<double>(), 0.025);
    EXPECT_LT(s["errors"]["H2"]["rmse"].get<double>(), 0.033);
}

TEST(StabilityWcmps, CourantNumberAboveOneBlowsUpAtTheStart) {
    // Map (time.dt_max raised so that C alone sets dt): at c0 = 10 m/s, C = 1.5 stops at
    // t = 0.06 s with a density error, C = 1 reaches 1.5 s.
    const std::vector<std::string> base{"eos.sound_speed=10", "time.dt_max=0.05", "time.end=0.3"};
    auto with = [&](const char* c) {
        auto s = base;
        s.push_back(c);
        return load_case_file(zhou_path(), coarse(s));
    };
    Real t = 0;
    EXPECT_EQ(outcome(with("time.courant=1.5"), &t), "density");
    EXPECT_LT(t, 0.1);
    EXPECT_EQ(outcome(with("time.courant=1.0")), "");
}

TEST(StabilityMps, IterationCapBelowTheFirstSolveIsASolverFailureAndAboveItRuns) {
    // Map: CG + Jacobi to 1e-9 needs between 50 and 100 iterations for the first solve (1715
    // unknowns): a cap of 50 stops at step 0 with kind "solver", a cap of 100 reaches 1.5 s.
    Real t = 1;
    EXPECT_EQ(outcome(load_case_file(zhou_path(),
                                     coarse({"solver.method=mps", "implicit_mps.max_iterations=50",
                                             "time.end=0.3"})),
                      &t),
              "solver");
    EXPECT_EQ(t, 0.0);
    EXPECT_EQ(outcome(load_case_file(zhou_path(),
                                     coarse({"solver.method=mps", "implicit_mps.max_iterations=100",
                                             "time.end=0.3"}))),
              "");
}

TEST(StabilityMps, LongStepsBlowUpInThePlungingJetAndTwoMillisecondsPassTheImpact) {
    // Map "implicit MPS, time-step cap" at C = 0.5: a cap of 8 ms passes the first impact and
    // stops at t = 1.41 s with a density error in the plunging jet; 8.5 ms and more stop at the
    // start (t < 0.1 s); 2 ms runs past the impact (to 0.75 s here; it stops at 1.43 s in the
    // plunging jet, docs/stability; 1 ms is stable to 1.5 s at every C up to 1). Before the
    // gradient of nu_t took fluid neighbours only (sps.nut_gradient, 2026-12-13), 8 ms stopped at
    // the first impact (t = 0.66 s): a bed particle in the corner at the wall, pushed along its
    // shear by 2 S.grad(nu_t) (kernels/viscous.hpp).
    const std::vector<std::string> base{"solver.method=mps", "time.courant=0.5"};
    auto with = [&](const char* dt, const char* end) {
        auto s = base;
        s.push_back(dt);
        s.push_back(end);
        return load_case_file(zhou_path(), coarse(s));
    };
    Real t = 0;
    const std::string k = outcome(with("time.dt_max=0.008", "time.end=1.5"), &t);
    EXPECT_TRUE(k == "density" || k == "velocity") << k;
    EXPECT_GT(t, 1.0);  // after the first impact (0.66 s)
    EXPECT_EQ(outcome(with("time.dt_max=0.002", "time.end=0.75")), "");
}

}  // namespace wcmps
