// SPDX-License-Identifier: MIT
// run_case (engine/driver/run.cpp): continuing a run into the longer channel that a later time.end
// models, the refusals of a restart, snapshots that hold only computed fields, stop requests in
// every phase, and the progress line's durations.
#include "engine/driver/run.hpp"

#include "engine/analysis/signal.hpp"
#include "engine/case/loader.hpp"
#include "engine/io/checkpoint.hpp"
#include "tests/support/cases.hpp"
#include "tests/support/files.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace wcmps {

namespace {
fs::path scratch(const std::string& name) {
    const fs::path p = test::scratch_root("wcmps_run") / name;
    fs::create_directories(p.parent_path());
    return p;
}

std::string read(const fs::path& p) {
    return test::read_text(p);
}

/// probes.csv by column name.
std::map<std::string, std::vector<double>> columns(const fs::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');)
        names.push_back(c);
    std::map<std::string, std::vector<double>> out;
    while (std::getline(in, line)) {
        std::stringstream ls(line);
        std::string v;
        for (std::size_t k = 0; k < names.size() && std::getline(ls, v, ','); ++k)
            out[names[k]].push_back(std::stod(v));
    }
    return out;
}

RunResult run(const std::vector<std::string>& sets, const fs::path& out,
              const std::string& restart = "") {
    RunOptions o;
    o.quiet = true;
    o.out_dir = out.string();
    o.restart = restart;
    return run_case(load_case_file(test::zhou_case_path(), sets), o);
}

const std::vector<std::string> kCoarse{"particles.spacing=0.02", "output.snapshots=false",
                                       "output.checkpoint_wall_interval=0"};
std::vector<std::string> with(std::vector<std::string> s, const std::vector<std::string>& more) {
    s.insert(s.end(), more.begin(), more.end());
    return s;
}

/// RMS over t >= t0 of the difference of two probe columns after the 20 Hz zero-phase
/// low-pass of the errors in summary.json (reference.lowpass_hz).
double rms_difference(const std::vector<double>& t, const std::vector<double>& a,
                      const std::vector<double>& b, double t0) {
    const double fs = 1 / (t[1] - t[0]);
    const auto la = signal::lowpass(a, fs, 20.0), lb = signal::lowpass(b, fs, 20.0);
    double s = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size() && k < la.size() && k < lb.size(); ++k)
        if (t[k] >= t0 - 1e-9) {
            s += (la[k] - lb[k]) * (la[k] - lb[k]);
            ++n;
        }
    return std::sqrt(s / n);
}
}  // namespace

TEST(Run, ContinuedIntoTheLongerChannelOfALaterEndTimeItStaysWithinTheEnsembleScatter) {
    // With tank.truncate (the default) a run to 0.2 s models 2.54 m of the 3.22 m Zhou tank;
    // its continuation to 1.0 s needs the whole tank. The particles are placed into the longer
    // scene (engine/driver/restart.hpp), so the continued run is the uninterrupted one up to the
    // round-off of a different particle set (the kernels' lane sums depend on where a particle
    // sits in the arrays, so even the first 0.2 s of two runs with other walls differ in the
    // last bits, and the flow amplifies that). The agreement reached, and tested: the continued
    // run is as close to an ensemble of uninterrupted runs, whose sound speed differs by
    // 1e-4 ... 4e-4 m/s, as a member of that ensemble is. For every probe (20 Hz low-passed,
    // after 0.2 s) the median of its RMS distances to the five members is at most 2.5 times the
    // median distance between two members. 2.5 bounds every genuine member: over all 5-member
    // subsets of two 10-member ensembles (C = 0.25 and 0.6, l0 = 0.02 m) a sixth member's ratio
    // reached 1.46-2.28 (H2 lowest, the front highest); the continued runs measured 0.96-1.48.
    // (The earlier test, distance to one member at most the largest distance between two,
    // failed two of five genuine members at C = 0.6: docs/notebook/2026-12-23-issue24-speed.md.)
    // A restart that loses state is many times farther.
    const fs::path part = scratch("long_part"), cont = scratch("long_cont");
    ASSERT_EQ(run(with(kCoarse, {"time.end=0.2"}), part).exit_code, kExitOk);
    const auto s1 = nlohmann::json::parse(read(part / "summary.json"));
    ASSERT_TRUE(s1["derived"]["tank_truncated"].get<bool>());
    const RunResult r =
        run(with(kCoarse, {"time.end=1.0"}), cont, (part / "checkpoint.h5").string());
    ASSERT_EQ(r.exit_code, kExitOk) << r.message;
    const auto s2 = nlohmann::json::parse(read(cont / "summary.json"));
    EXPECT_FALSE(s2["derived"]["tank_truncated"].get<bool>());
    EXPECT_EQ(s2["particles"]["fluid_at_end"], s1["particles"]["fluid"]);  // none lost
    std::vector<std::map<std::string, std::vector<double>>> ens;
    for (int k = 0; k <= 4; ++k) {
        const fs::path out = scratch("long_ens" + std::to_string(k));
        char c0[64];
        std::snprintf(c0, sizeof c0, "eos.sound_speed=%.6f", 35.0 + k * 1e-4);
        ASSERT_EQ(run(with(kCoarse, {"time.end=1.0", c0}), out).exit_code, kExitOk);
        ens.push_back(columns(out / "probes.csv"));
    }
    const auto c = columns(cont / "probes.csv");
    const std::vector<double>& t = ens[0].at("t_s");
    ASSERT_EQ(c.at("t_s"), t);
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const std::size_t h = v.size() / 2;
        return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
    };
    for (const char* p : {"H1_depth_m", "H2_depth_m", "P_pressure_Pa", "front_x_m"}) {
        std::vector<double> pairs, to_members;
        for (std::size_t i = 0; i < ens.size(); ++i) {
            to_members.push_back(rms_difference(t, c.at(p), ens[i].at(p), 0.2));
            for (std::size_t j = i + 1; j < ens.size(); ++j)
                pairs.push_back(rms_difference(t, ens[i].at(p), ens[j].at(p), 0.2));
        }
        const double scatter = median(pairs), d = median(to_members);
        EXPECT_LE(d, 2.5 * scatter) << p << ": the continued run's median distance " << d
                                    << " against the members' " << scatter;
        EXPECT_GT(scatter, 0) << p;
    }
}

TEST(Run, AnInterruptedRunContinuedToItsOwnEndTimeIsTheUninterruptedRunBitForBit) {
    // The common restart: the same time.end, so the same (truncated) channel.
    const fs::path whole = scratch("same_whole"), cut = scratch("same_cut"),
                   cont = scratch("same_cont");
    const auto s = with(kCoarse, {"time.end=0.3"});
    ASSERT_EQ(run(s, whole).exit_code, kExitOk);
    std::thread killer([] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        std::raise(SIGTERM);
    });
    const RunResult r = run(s, cut);
    killer.join();
    ASSERT_EQ(r.exit_code, kExitInterrupted) << "the run ended before the signal";
    const fs::path kept = cut.string() + ".interrupted";
    ASSERT_EQ(run(s, cont, (kept / "checkpoint.h5").string()).exit_code, kExitOk);
    EXPECT_EQ(read(whole / "probes.csv"), read(cont / "probes.csv"));
}

TEST(Run, ARestartWhoseEndTimeIsBeforeTheCheckpointSaysSo) {
    const fs::path part = scratch("early_part");
    ASSERT_EQ(run(with(kCoarse, {"time.end=0.1"}), part).exit_code, kExitOk);
    try {
        run(with(kCoarse, {"time.end=0.05"}), scratch("early_cont"),
            (part / "checkpoint.h5").string());
        FAIL() << "accepted";
    } catch (const CaseError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("time.end = 0.05 s lies before the checkpoint's time 0.1 s"),
                  std::string::npos)
            << m;
        EXPECT_EQ(m.find("truncat"), std::string::npos) << m;
    }
    EXPECT_FALSE(fs::exists(scratch("early_cont")));
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
}
std::vector<std::string> datasets(const fs::path& h5) {
    std::vector<std::string> names;
    const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0) << h5;
    H5Literate(f, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, collect_name, &names);
    H5Fclose(f);
    return names;
}
bool has(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

TEST(Run, SnapshotsHoldOnlyTheFieldsTheMethodComputes) {
    struct Case {
        std::vector<std::string> sets;
        bool rho, n_continuity, nu_t;
    };
    const std::vector<Case> cases{
        {{"remedies.preset=none"}, false, false, true},
        {{"remedies.preset=quiet"}, false, true, true},
        {{"remedies.preset=none", "sps.enabled=false"}, false, false, false},
        {{"solver.method=iisph"}, true, false, true},
    };
    int k = 0;
    for (const Case& c : cases) {
        const fs::path out = scratch("fields" + std::to_string(k++));
        const auto s = with(c.sets, {"particles.spacing=0.04", "time.end=0.01",
                                     "output.checkpoint_wall_interval=0"});
        ASSERT_EQ(run(s, out).exit_code, kExitOk);
        const auto names = datasets(out / "snapshots/snap_00000.h5");
        EXPECT_EQ(has(names, "rho"), c.rho) << c.sets[0];
        EXPECT_EQ(has(names, "n_continuity"), c.n_continuity) << c.sets[0];
        EXPECT_EQ(has(names, "nu_t"), c.nu_t) << c.sets[0];
        for (const char* always : {"x", "y", "u", "v", "p", "n", "kind", "id", "body", "parent"})
            EXPECT_TRUE(has(names, always)) << always;
        const std::string xdmf = read(out / "particles.xdmf");
        EXPECT_EQ(xdmf.find(":/rho<") != std::string::npos, c.rho);
        const auto j = nlohmann::json::parse(read(out / "summary.json"));
        EXPECT_EQ(j["snapshot_fields_omitted"].size(),
                  static_cast<std::size_t>(!c.rho + !c.n_continuity + !c.nu_t));
    }
}

// summary.json says which precision ran and why (solver.precision "auto": single for WC-MPS,
// double for the implicit solvers; an explicit choice is taken as given).
TEST(Run, SummarySaysWhichPrecisionRanAndWhy) {
    struct Case {
        std::vector<std::string> sets;
        const char* precision;
        const char* reason;
    };
    const std::vector<Case> cases{
        {{}, "single", "\"auto\": single"},
        {{"solver.precision=double"}, "double", "\"double\""},
        {{"solver.method=mps"}, "double", "the only precision of solver.method = \"mps\""},
    };
    int k = 0;
    for (const Case& c : cases) {
        const fs::path out = scratch("precision" + std::to_string(k++));
        ASSERT_EQ(run(with(c.sets, with(kCoarse, {"time.end=0.002"})), out).exit_code, kExitOk);
        const auto j = nlohmann::json::parse(read(out / "summary.json"));
        EXPECT_EQ(j["solver"]["precision"], c.precision) << k;
        const std::string why = j["solver"]["precision_reason"].get<std::string>();
        EXPECT_NE(why.find(c.reason), std::string::npos) << why;
    }
}

TEST(Run, AStopRequestDuringTheSetUpEndsItWithoutWritingAnything) {
    // A scene of 1.15 million fluid particles (Zhou at l0 = 0.8 mm) takes seconds to build; the
    // signal comes 0.2 s into it. Had the stop waited for the end of the set-up, the run would
    // have entered its loop, written its folder and reported a time: "during the set-up" and the
    // untouched disk show that it was taken inside.
    const fs::path out = scratch("setup_stop");
    std::thread killer([] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        std::raise(SIGINT);
    });
    const RunResult r = run({"particles.spacing=0.0008", "time.end=0.001"}, out);
    killer.join();
    EXPECT_EQ(r.exit_code, kExitInterrupted);
    EXPECT_NE(r.message.find("during the set-up"), std::string::npos) << r.message;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".setup_stop"), std::string::npos) << e.path();
}

TEST(Run, AStopRequestInsideALongStepRollsItBackAndTheCheckpointContinuesTheRun) {
    // IISPH at l0 = 4 mm (45,000 fluid particles) with 100 Jacobi iterations per step: steps of
    // about half a second (1 thread), a few to time.end (dt <= 0.25 sqrt(l0/g) = 5 ms). The signal
    // comes early in the second step (the first one shows that steps are long and makes the next
    // ones interruptible): the run must stop inside the pressure iteration, not at the end of the
    // step, and its checkpoint holds the first step, whose continuation gives the uninterrupted
    // run's probes bit for bit.
    const auto s = std::vector<std::string>{
        "particles.spacing=0.004",  "solver.method=iisph",    "iisph.min_iterations=100",
        "iisph.max_iterations=100", "output.snapshots=false", "output.checkpoint_wall_interval=0",
        "time.dt_max=0.01",         "time.end=0.015"};
    const fs::path whole = scratch("step_whole"), cut = scratch("step_cut"),
                   cont = scratch("step_cont");
    ASSERT_EQ(run(s, whole).exit_code, kExitOk);
    const auto j = nlohmann::json::parse(read(whole / "summary.json"));
    const double steps = j["run"]["steps"].get<double>();
    const double per_step = j["solver"]["iterations"].get<double>() > 0
                                ? j["phase_times_s"]["iisph_iterations"].get<double>() / steps
                                : 0.0;
    ASSERT_GE(steps, 3);
    ASSERT_GT(per_step, 0.25) << "steps too short for the test";
    const auto t0 = std::chrono::steady_clock::now();
    double signal_at = 0;
    std::thread killer([&] {
        std::this_thread::sleep_for(std::chrono::duration<double>(2.5 * per_step));
        signal_at = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::raise(SIGTERM);
    });
    const RunResult r = run(s, cut);
    const double end = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    killer.join();
    ASSERT_EQ(r.exit_code, kExitInterrupted) << r.message;
    const fs::path kept = cut.string() + ".interrupted";
    const auto k = nlohmann::json::parse(read(kept / "summary.json"));
    const std::string where = k["run"]["stop"].get<std::string>();
    EXPECT_NE(where.find("during the IISPH iteration; the step was rolled back"), std::string::npos)
        << where;
    const io::Checkpoint c = io::read_checkpoint((kept / "checkpoint.h5").string());
    EXPECT_EQ(c.step, k["run"]["steps"].get<long>());
    std::cout << "stopped " << end - signal_at << " s after the signal, in step " << c.step + 1
              << " (a step takes " << per_step << " s)\n";
    ASSERT_EQ(run(s, cont, (kept / "checkpoint.h5").string()).exit_code, kExitOk);
    EXPECT_EQ(read(whole / "probes.csv"), read(cont / "probes.csv"));
}

TEST(Run, DurationsAreNeverNegativeOrAbsurd) {
    EXPECT_EQ(duration_text(-5), "--:--");
    EXPECT_EQ(duration_text(NAN), "--:--");
    EXPECT_EQ(duration_text(INFINITY), "--:--");
    EXPECT_EQ(duration_text(65), "01:05");
    EXPECT_EQ(duration_text(3725), "1:02:05");
    EXPECT_EQ(duration_text(90061), "1 d 01:01:01");
    EXPECT_EQ(duration_text(1e18), "> 100 days");
}

}  // namespace wcmps
