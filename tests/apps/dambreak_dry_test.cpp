// SPDX-License-Identifier: MIT
// apps/dambreak_dry as a user runs it: exit status, messages and outputs.
#include "engine/io/checkpoint.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
struct Result {
    int status;
    std::string output;  // stdout + stderr
};

Result run(const std::string& args) {
    const std::string cmd = std::string(WCMPS_DAMBREAK_DRY) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf{};
    while (p && fgets(buf.data(), buf.size(), p))
        out += buf.data();
    const int st = p ? pclose(p) : -1;
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

fs::path scratch(const std::string& name) {
    const fs::path p = wcmps::test::scratch_root("wcmps_app") / name;
    fs::create_directories(p.parent_path());
    return p;
}

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const std::string kFast = "--no-plots --quiet --set particles.spacing=0.04 ";
}  // namespace

TEST(DambreakDry, BadInputIsRejectedWithExitStatus2AndANamedProblem) {
    struct Case {
        std::string args, expect;
    };
    const fs::path bad = scratch("bad.toml");
    std::ofstream(bad) << "[case]\nname = \"x\"\n[tank\nlength = 1\n";
    const fs::path unknown = scratch("unknown.toml");
    std::ofstream(unknown) << read(fs::path(WCMPS_SOURCE_DIR) / "cases/zhou_1999/case.toml")
                           << "\n[sps]\ncss = 0.1\n";
    const std::vector<Case> cases{
        {"--case " + bad.string(), "malformed case file"},
        {"--case " + unknown.string(), "unknown key 'sps.css' (did you mean 'sps.cs'?)"},
        {"--case /no/such/case.toml", "cannot open the case file"},
        {"--set particles.spacing=-0.01", "key 'particles.spacing': must be > 0"},
        {"--set water.column.x_max=4.0", "key 'water.column.x_max': lies outside the tank"},
        {"--set time.courant=2.5", "key 'time.courant': must be <= 2"},
        {"--set eos.sound_speed=fast", "key 'eos.sound_speed': must be a number"},
        {"--set time.edn=1", "unknown key 'time.edn' (did you mean 'time.end'?)"},
        {"--bogus-option", "bogus"},
    };
    for (const Case& c : cases) {
        const Result r = run(kFast + c.args);
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    }
}

TEST(DambreakDry, ShortRunWritesEveryOutput) {
    const fs::path out = scratch("short");
    const Result r = run(kFast + "--set time.end=0.1 --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"probes.csv", "summary.json", "particles.xdmf", "case.toml",
                          "snapshots/snap_00000.h5", "snapshots/snap_00002.h5"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    std::ifstream csv(out / "probes.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header,
              "t_s,H1_depth_m,H2_depth_m,P_pressure_Pa,front_x_m,E_kin_J_per_m,E_pot_J_per_m");
    const auto j = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(j["status"], "completed");
    EXPECT_NEAR(j["run"]["simulated_time_s"].get<double>(), 0.1, 1e-12);
    EXPECT_GT(j["run"]["particle_steps_per_s"].get<double>(), 0);
    EXPECT_EQ(j["particles"]["fluid"], 30 * 15);
    EXPECT_EQ(j["run"]["particles_lost"], 0);
    EXPECT_NEAR(j["derived"]["n0"].get<double>(), 4.1983, 5e-5);
    EXPECT_EQ(j["derived"]["dummy_layers"], 3);
    EXPECT_DOUBLE_EQ(j["parameters"]["particles"]["spacing"].get<double>(), 0.04);
    EXPECT_TRUE(j["derived"].contains("c0_m_per_s"));
}

TEST(DambreakDry, BlowUpStopsWithAMessageKeepsTheLastGoodStateAndEarlierResults) {
    const fs::path out = scratch("blow");
    // A good run first.
    ASSERT_EQ(run(kFast + "--set time.end=0.05 --out " + out.string()).status, 0);
    const std::string before = read(out / "summary.json");
    // Then one that blows up into the same folder: c0 far too low.
    const Result r = run(kFast + "--set eos.sound_speed=1 --set time.end=2 --out " + out.string());
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("run stopped"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("density error"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(" at t = "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("particle "), std::string::npos) << r.output;
    EXPECT_EQ(read(out / "summary.json"), before) << "a failed run destroyed earlier results";
    const fs::path failed = out.string() + ".failed";
    EXPECT_TRUE(fs::exists(failed / "snapshots/last_good.h5"));
    const auto j = nlohmann::json::parse(read(failed / "summary.json"));
    EXPECT_EQ(j["status"], "failed");
    EXPECT_EQ(j["failure"]["kind"], "density");
}

TEST(DambreakDry, ListKeysDocumentsEveryKey) {
    const Result r = run("--list-keys");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.output.find("`particles.spacing` | number | m | required"), std::string::npos);
    EXPECT_NE(r.output.find("`eos.sound_speed`"), std::string::npos);
    EXPECT_NE(r.output.find("`time.end`"), std::string::npos);
}

TEST(DambreakWet, RunsTheJanosiCaseByDefaultAndRejectsBadInput) {
    const std::string wet = std::string(WCMPS_DAMBREAK_WET);
    FILE* p = popen((wet + " --print-case 2>&1").c_str(), "r");
    std::string out;
    std::array<char, 4096> buf{};
    while (p && fgets(buf.data(), buf.size(), p))
        out += buf.data();
    EXPECT_EQ(WEXITSTATUS(pclose(p)), 0);
    EXPECT_NE(out.find("janosi_2004"), std::string::npos);
    EXPECT_NE(out.find("lift_speed = 1.5"), std::string::npos);
    p = popen((wet + " --set gate.lift_speed=-1 2>&1").c_str(), "r");
    out.clear();
    while (p && fgets(buf.data(), buf.size(), p))
        out += buf.data();
    EXPECT_EQ(WEXITSTATUS(pclose(p)), 2);
    EXPECT_NE(out.find("key 'gate.lift_speed': must be >= 0"), std::string::npos) << out;
}

TEST(DambreakDry, SigkillAtAnyMomentLeavesEveryEarlierOutputReadable) {
    // Fault injection (issue 7): SIGKILL at three moments (1.2, 1.6 and 2 s of wall time after
    // the first checkpoint, so that probes.csv has been flushed at least once) of a run that
    // writes a snapshot every 2 ms of simulated time and a checkpoint every 20 steps. In the
    // working folder every snapshot and the checkpoint must read, probes.csv must hold whole rows
    // (all but perhaps the last), and the checkpoint must continue the run.
    for (const int ms : {1200, 1600, 2000}) {
        const fs::path out = scratch("killed_" + std::to_string(ms));
        const std::string cmd =
            std::string(WCMPS_DAMBREAK_DRY) + " " + kFast +
            "--set time.end=20 --set tank.truncate=false --set output.snapshot_interval=0.002 "
            "--set output.checkpoint_steps=20 --out " +
            out.string() + " >/dev/null 2>&1 & p=$!; n=0; until ls " + out.parent_path().string() +
            "/." + out.filename().string() +
            ".partial-*/checkpoint.h5 >/dev/null 2>&1 || [ $n -gt 600 ]; do "
            "sleep 0.05; n=$((n+1)); done; sleep " +
            std::to_string(ms / 1000.0) + "; kill -9 $p; wait $p";
        ASSERT_NE(std::system(cmd.c_str()), -1);
        EXPECT_FALSE(fs::exists(out));  // the output folder appears only at the end
        fs::path work;
        for (const auto& e : fs::directory_iterator(out.parent_path()))
            if (e.path().filename().string().rfind("." + out.filename().string() + ".partial-",
                                                   0) == 0)
                work = e.path();
        ASSERT_FALSE(work.empty()) << "no working folder of the killed run";
        int snaps = 0;
        for (const auto& e : fs::directory_iterator(work / "snapshots")) {
            if (e.path().extension() != ".h5") continue;  // *.h5.tmp: the write that was cut
            EXPECT_NO_THROW(wcmps::io::read_snapshot_attribute(e.path().string(), "time_s"))
                << e.path();
            ++snaps;
        }
        EXPECT_GT(snaps, 0);
        ASSERT_TRUE(fs::exists(work / "checkpoint.h5")) << ms << " ms";
        const wcmps::io::Checkpoint c =
            wcmps::io::read_checkpoint((work / "checkpoint.h5").string());
        EXPECT_GT(c.step, 0);
        std::istringstream csv(read(work / "probes.csv"));
        std::string line, header;
        std::getline(csv, header);
        const auto cols = std::count(header.begin(), header.end(), ',');
        std::vector<std::string> lines;
        while (std::getline(csv, line))
            lines.push_back(line);
        ASSERT_GT(lines.size(), 1u);
        for (std::size_t k = 0; k + 1 < lines.size(); ++k)
            ASSERT_EQ(std::count(lines[k].begin(), lines[k].end(), ','), cols) << lines[k];
        // The checkpoint continues the run (a little further than where it was written).
        const fs::path cont = scratch("killed_cont_" + std::to_string(ms));
        const Result r =
            run("--restart " + (work / "checkpoint.h5").string() +
                " --no-plots --quiet --set time.end=" + std::to_string(c.time + 0.005) + " --out " +
                cont.string());
        EXPECT_EQ(r.status, 0) << r.output;
        fs::remove_all(work);
    }
}

TEST(DambreakDry, RestartFromSomethingElseIsRejectedWithExitStatus2) {
    const fs::path junk = scratch("junk.h5");
    std::ofstream(junk) << "not hdf5";
    Result r = run("--restart " + junk.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("not a readable HDF5 file"), std::string::npos) << r.output;
    r = run("--restart " + scratch("missing.h5").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("no such file"), std::string::npos) << r.output;
}
