// SPDX-License-Identifier: MIT
// Checkpoints (issue 7): the file round-trips every non-scratch field exactly; a run
// restarted from step k matches the uninterrupted run bit for bit; checkpoints of another
// version, layout or case are refused with a message.
#include "engine/io/checkpoint.hpp"

#include "engine/case/loader.hpp"
#include "engine/driver/run.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"
#include "tests/support/files.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace wcmps {

namespace {
fs::path scratch(const std::string& name) {
    const fs::path p = wcmps::test::scratch_root("wcmps_ckpt") / name;
    fs::create_directories(p.parent_path());
    return p;
}

std::string zhou_path() {
    return test::zhou_case_path();
}

/// Every non-scratch field of two stores, bitwise.
bool same_state(const ParticleStore& a, const ParticleStore& b) {
    if (a.size() != b.size()) return false;
    const auto n = static_cast<std::size_t>(a.size());
    for (int f = 0; f < kNumRealFields; ++f) {
        if (kRealFieldInfo[f].role == FieldRole::Scratch) continue;
        const auto fa = a.span(static_cast<RealField>(f)), fb = b.span(static_cast<RealField>(f));
        if (!std::equal(fa.begin(), fa.begin() + n, fb.begin())) {
            ADD_FAILURE() << "field " << kRealFieldInfo[f].name << " differs";
            return false;
        }
    }
    for (int f = 0; f < kNumIntFields; ++f) {
        if (kIntFieldInfo[f].role == FieldRole::Scratch) continue;
        const auto fa = a.span(static_cast<IntField>(f)), fb = b.span(static_cast<IntField>(f));
        if (!std::equal(fa.begin(), fa.begin() + n, fb.begin())) {
            ADD_FAILURE() << "field " << kIntFieldInfo[f].name << " differs";
            return false;
        }
    }
    return true;
}

std::string read(const fs::path& p) {
    return test::read_text(p);
}

// tank.truncate = false: with it the channel would end where the front cannot reach by
// time.end, and runs to different end times would have different walls.
const std::vector<std::string> kCoarse{"particles.spacing=0.02", "output.snapshot_interval=0.05",
                                       "output.checkpoint_wall_interval=0", "tank.truncate=false"};
}  // namespace

TEST(Checkpoint, RoundTripsEveryNonScratchFieldExactly) {
    io::Checkpoint c;
    c.time = 0.123456789012345678;
    c.step = 4321;
    c.case_name = "x";
    c.case_toml = std::string(100000, 'a');  // long texts too
    c.case_dir = "/some/dir";
    c.sim_state = "{\"a\":1}";
    c.run_state = "{\"b\":[1,2]}";
    c.particles.resize(257);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1e3, 1e3);
    for (int f = 0; f < kNumRealFields; ++f)
        for (double& v : c.particles.span(static_cast<RealField>(f)))
            v = u(rng);
    for (int f = 0; f < kNumIntFields; ++f)
        for (std::int32_t& v : c.particles.span(static_cast<IntField>(f)))
            v = static_cast<std::int32_t>(rng() % 1000);
    const fs::path p = scratch("roundtrip.h5");
    io::write_checkpoint(p.string(), c);
    EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
    const io::Checkpoint r = io::read_checkpoint(p.string());
    EXPECT_EQ(r.time, c.time);
    EXPECT_EQ(r.step, c.step);
    EXPECT_EQ(r.case_toml, c.case_toml);
    EXPECT_EQ(r.case_dir, c.case_dir);
    EXPECT_EQ(r.sim_state, c.sim_state);
    EXPECT_EQ(r.run_state, c.run_state);
    EXPECT_TRUE(same_state(r.particles, c.particles));
}

TEST(Checkpoint, OtherVersionsLayoutsAndFilesAreRefusedWithAMessage) {
    io::Checkpoint c;
    c.particles.resize(3);
    const fs::path p = scratch("v.h5");
    io::write_checkpoint(p.string(), c);
    {  // Pretend a later engine wrote it.
        const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t a = H5Aopen(f, "checkpoint_version", H5P_DEFAULT);
        const int v = io::kCheckpointVersion + 1;
        H5Awrite(a, H5T_NATIVE_INT, &v);
        H5Aclose(a);
        H5Fclose(f);
    }
    auto message = [](const fs::path& file) {
        try {
            io::read_checkpoint(file.string());
        } catch (const io::CheckpointError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(message(p).find("version"), std::string::npos) << message(p);
    // A snapshot is HDF5 but not a checkpoint; a text file is not HDF5; a missing file.
    ParticleStore s(2);
    const fs::path snap = scratch("snap.h5");
    io::write_snapshot(snap.string(), s, 0, 0);
    EXPECT_NE(message(snap).find("not a wcmps checkpoint"), std::string::npos) << message(snap);
    const fs::path txt = scratch("t.h5");
    std::ofstream(txt) << "hello";
    EXPECT_NE(message(txt).find("not a readable HDF5 file"), std::string::npos) << message(txt);
    EXPECT_NE(message(scratch("none.h5")).find("no such file"), std::string::npos);
}

TEST(Restart, FromStepKMatchesTheUninterruptedRunBitForBit) {
    // The state of the engine is the non-scratch fields plus save_state(): after k steps,
    // a Simulation rebuilt from the case and restored must take the same m steps bitwise.
    for (const char* method : {"solver.method=wcmps", "solver.method=mps"}) {
        std::vector<std::string> sets = kCoarse;
        sets.push_back(method);
        const CaseConfig cfg = load_case_file(zhou_path(), sets);
        Simulation a(cfg);
        for (int k = 0; k < 300; ++k)
            a.step();
        io::Checkpoint c;
        c.sim_state = a.save_state();
        c.particles.copy_state_from(a.particles());
        const fs::path p = scratch("k.h5");
        io::write_checkpoint(p.string(), c);
        for (int k = 0; k < 200; ++k)
            a.step();
        Simulation b(cfg);
        const io::Checkpoint r = io::read_checkpoint(p.string());
        b.restore_state(r.particles, r.sim_state);
        EXPECT_EQ(b.steps(), 300);
        for (int k = 0; k < 200; ++k)
            b.step();
        EXPECT_EQ(a.time(), b.time()) << method;
        EXPECT_TRUE(same_state(a.particles(), b.particles())) << method;
    }
}

TEST(Restart, RunContinuedFromItsEndCheckpointReproducesTheWholeRun) {
    // run_case: 0.1 s, then --restart to 0.2 s, against 0.2 s at once. 0.1 s is a snapshot time
    // of the long run, so both land on it; probes, snapshots and the end state must agree.
    const fs::path whole = scratch("whole"), part = scratch("part"), cont = scratch("cont");
    RunOptions o;
    o.quiet = true;
    std::vector<std::string> s2 = kCoarse;
    s2.push_back("time.end=0.2");
    std::vector<std::string> s1 = kCoarse;
    s1.push_back("time.end=0.1");
    o.out_dir = whole.string();
    ASSERT_EQ(run_case(load_case_file(zhou_path(), s2), o).exit_code, kExitOk);
    o.out_dir = part.string();
    ASSERT_EQ(run_case(load_case_file(zhou_path(), s1), o).exit_code, kExitOk);
    ASSERT_TRUE(fs::exists(part / "checkpoint.h5"));
    o.out_dir = cont.string();
    o.restart = (part / "checkpoint.h5").string();
    ASSERT_EQ(run_case(load_case_file(zhou_path(), s2), o).exit_code, kExitOk);
    EXPECT_EQ(read(whole / "probes.csv"), read(cont / "probes.csv"));
    const io::Checkpoint a = io::read_checkpoint((whole / "checkpoint.h5").string());
    const io::Checkpoint b = io::read_checkpoint((cont / "checkpoint.h5").string());
    EXPECT_EQ(a.step, b.step);
    EXPECT_TRUE(same_state(a.particles, b.particles));
    // The earlier snapshots came along: the same list in both folders.
    EXPECT_EQ(read(whole / "particles.xdmf"), read(cont / "particles.xdmf"));
    EXPECT_TRUE(fs::exists(cont / "snapshots/snap_00001.h5"));
}

TEST(Restart, CheckpointOfAnotherCaseOrSettingIsRefused) {
    const fs::path part = scratch("refuse");
    RunOptions o;
    o.quiet = true;
    o.out_dir = part.string();
    std::vector<std::string> s1 = kCoarse;
    s1.push_back("time.end=0.01");
    ASSERT_EQ(run_case(load_case_file(zhou_path(), s1), o).exit_code, kExitOk);
    o.restart = (part / "checkpoint.h5").string();
    o.out_dir = scratch("refuse2").string();
    std::vector<std::string> other = s1;
    other.push_back("eos.sound_speed=20");
    try {
        run_case(load_case_file(zhou_path(), other), o);
        FAIL() << "restart with another sound speed was accepted";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("sound_speed"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out_dir));  // nothing written
    // time.end and output keys may change.
    std::vector<std::string> later = s1;
    later.push_back("time.end=0.02");
    later.push_back("output.snapshots=false");
    EXPECT_EQ(run_case(load_case_file(zhou_path(), later), o).exit_code, kExitOk);
}

TEST(Restart, SigtermEndsTheRunCleanlyWithACheckpointThatContinuesIt) {
    const fs::path out = scratch("sigterm"), cont = scratch("sigterm_cont");
    RunOptions o;
    o.quiet = true;
    o.out_dir = out.string();
    std::vector<std::string> s = kCoarse;
    s.push_back("time.end=20.0");  // far longer than the 0.7 s before the signal
    std::thread killer([] {
        std::this_thread::sleep_for(std::chrono::milliseconds(700));
        std::raise(SIGTERM);
    });
    const RunResult r = run_case(load_case_file(zhou_path(), s), o);
    killer.join();
    ASSERT_EQ(r.exit_code, kExitInterrupted) << r.message;
    // The interrupted run goes beside the output folder, which it never created.
    const fs::path kept = out.string() + ".interrupted";
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(r.out_dir, kept.string());
    ASSERT_TRUE(fs::exists(kept / "checkpoint.h5"));
    ASSERT_TRUE(fs::exists(kept / "summary.json"));
    EXPECT_NE(read(kept / "summary.json").find("\"interrupted\""), std::string::npos);
    const io::Checkpoint c = io::read_checkpoint((kept / "checkpoint.h5").string());
    EXPECT_GT(c.time, 0.0);
    EXPECT_LT(c.time, 20.0);
    // Continue to a little later than the interruption.
    std::vector<std::string> s2 = kCoarse;
    s2.push_back("time.end=" + std::to_string(c.time + 0.01));
    o.out_dir = cont.string();
    o.restart = (kept / "checkpoint.h5").string();
    EXPECT_EQ(run_case(load_case_file(zhou_path(), s2), o).exit_code, kExitOk);
}

}  // namespace wcmps
