// SPDX-License-Identifier: MIT
// apps/dambreak_dry as a user runs it: exit status, messages and outputs.
#include "engine/case/loader.hpp"
#include "engine/core/fields.hpp"
#include "engine/driver/resources.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "tests/support/files.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sched.h>
#include <set>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
struct Result {
    int status;
    std::string output;  // stdout + stderr
};

/// A shell command's exit status and its output (stdout, and stderr where the command sends it
/// there).
Result shell(const std::string& cmd) {
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf{};
    while (p && fgets(buf.data(), buf.size(), p))
        out += buf.data();
    const int st = p ? pclose(p) : -1;
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

Result run(const std::string& args) {
    return shell(std::string(WCMPS_DAMBREAK_DRY) + " " + args + " 2>&1");
}

fs::path scratch(const std::string& name) {
    const fs::path p = wcmps::test::scratch_root("wcmps_app") / name;
    fs::create_directories(p.parent_path());
    return p;
}

std::string read(const fs::path& p) {
    return wcmps::test::read_text(p);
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
        {"--set particles.spacing=-0.01",
         "bad case: --set particles.spacing=-0.01: key 'particles.spacing': must be > 0"},
        {"--case " + (fs::path(WCMPS_SOURCE_DIR) / "cases/zhou_1999/case.toml").string() +
             " --set particles.spacing=-0.01",
         "bad case: --set particles.spacing=-0.01: key 'particles.spacing': must be > 0"},
        {"--set water.column.x_max=4.0", "key 'water.column.x_max': lies outside the tank"},
        {"--set time.courant=2.5", "key 'time.courant': must be <= 2"},
        {"--set eos.sound_speed=fast", "key 'eos.sound_speed': must be a number"},
        {"--set time.edn=1", "unknown key 'time.edn' (did you mean 'time.end'?)"},
        // Issue 22: a block of a few particles, a probe key the kind does not use, overlapping
        // blocks, a reference file that is not there.
        {"--set particles.spacing=0.3",
         "--set particles.spacing=0.3: key 'water.column': is 2 particle spacings high"},
        {"--set probes.H1.wall=left", "key 'probes.H1.wall': has no effect on a depth probe"},
        {"--set water.bed.x_min=0 --set water.bed.x_max=3.22 --set water.bed.y_max=0.2",
         "key 'water.column': overlaps water.bed on x = 0..1.2 m, y = 0..0.2 m"},
        {"--set probes.H1.reference=reference/missing.csv",
         "key 'probes.H1.reference': " WCMPS_SOURCE_DIR
         "/cases/zhou_1999/reference/missing.csv: cannot open"},
        {"--list-keys=html", "html not in {text,markdown}"},
        {"--bogus-option", "bogus"},
    };
    for (const Case& c : cases) {
        const Result r = run(kFast + c.args);
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    }
}

TEST(DambreakDry, ABadSolidIsRefusedNamingItsKeyBeforeAnythingIsWritten) {
    // Issue 33: a polygon that crosses itself, a polyline of one point, a solid outside the
    // tank, a profile that is not there: exit 2, one line naming the key and the problem, no
    // output folder.
    struct Case {
        std::string args, expect;
    };
    const std::vector<Case> cases{
        {"--set solids.s.shape=polygon --set 'solids.s.points=[[1.3,0.0],[1.5,0.2],[1.5,0.0],[1.3,"
         "0.2]]'",
         "key 'solids.s.points': the polygon crosses itself at (1.4, 0.1)"},
        {"--set solids.s.shape=polyline --set 'solids.s.points=[[1.3,0.1]]'",
         "key 'solids.s.points': the polyline has fewer than 2 points"},
        {"--set solids.s.shape=box --set solids.s.x_min=4 --set solids.s.x_max=5 --set "
         "solids.s.y_min=0 --set solids.s.y_max=1",
         "key 'solids.s.shape': lies outside the tank"},
        {"--set solids.s.shape=profile --set solids.s.file=bed.csv", "cannot open the profile"},
    };
    for (const Case& c : cases) {
        const fs::path out = scratch("bad_solid");
        const Result r = run(kFast + c.args + " --out " + out.string());
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(fs::exists(out)) << c.args;
    }
}

TEST(DambreakDry, PreviewDrawsTheSceneAndItsCountsWithoutRunning) {
    // Issue 33: --preview builds the scene, writes <out>.preview/ (particles.csv, scene.json,
    // scene.png), prints the counts and exits 0; nothing runs and the output folder is not
    // made. A second preview replaces the first; a folder of the user's is refused.
    const fs::path out = scratch("preview_case");
    const std::string solid =
        "--set solids.block.shape=box --set solids.block.x_min=2.0 --set solids.block.x_max=2.2 "
        "--set solids.block.y_min=0 --set solids.block.y_max=0.2 ";
    for (int k = 0; k < 2; ++k) {
        const Result r = run(kFast + solid + "--preview --out " + out.string());
        EXPECT_EQ(r.status, 0) << r.output;
        EXPECT_NE(r.output.find("fluid, "), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("2 bodies; 4 probes"), std::string::npos) << r.output;
    }
    const fs::path dir = out.string() + ".preview";
    EXPECT_TRUE(fs::exists(dir / "particles.csv"));
    EXPECT_TRUE(fs::exists(dir / "scene.json"));
    EXPECT_TRUE(fs::exists(dir / "scene.png"));
    EXPECT_FALSE(fs::exists(out));
    const std::string json = read(dir / "scene.json");
    EXPECT_NE(json.find("\"block\""), std::string::npos);
    EXPECT_NE(json.find("\"normal\""), std::string::npos);  // the wall sensor's
    const fs::path mine = scratch("preview_mine");
    fs::create_directories(mine.string() + ".preview");
    std::ofstream(mine.string() + ".preview/notes.txt") << "mine\n";
    const Result refused = run(kFast + "--preview --out " + mine.string());
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_EQ(read(mine.string() + ".preview/notes.txt"), "mine\n");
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

// Issue 22, item 6: --list-keys is plain text for a terminal; --list-keys=markdown is the table
// of cases/README.md.
TEST(DambreakDry, ListKeysPrintsPlainTextAndTheMarkdownTableOnRequest) {
    const Result r = run("--list-keys");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.output.find("\nparticles.spacing  (number, m)\n    required; range > 0\n"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("\nprobes.<name>.diameter  (number, m)\n    required for wall_pressure"),
              std::string::npos);
    EXPECT_EQ(r.output.find("&lt;"), std::string::npos);
    EXPECT_EQ(r.output.find("| `"), std::string::npos);
    const Result md = run("--list-keys=markdown");
    EXPECT_EQ(md.status, 0);
    EXPECT_NE(md.output.find("| `particles.spacing` | number | m | required |"), std::string::npos);
    EXPECT_NE(read(fs::path(WCMPS_SOURCE_DIR) / "cases/README.md").find(md.output),
              std::string::npos)
        << "cases/README.md is out of date: run tools/update_key_table.py";
}

// Issue 22, item 8: --print-case prints the shortest text of every number, and the printed case,
// run again from the case folder, prints the same.
TEST(DambreakDry, PrintCaseIsShortAndReadsBackTheSame) {
    const Result r = run("--print-case");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("\nxsph = 0.05\n"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\nx = 2.725\n"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("0000000"), std::string::npos) << r.output;
    // The references are relative to the case folder: the printed case goes into a copy of it.
    const fs::path dir = scratch("printed_case");
    fs::remove_all(dir);
    fs::copy(fs::path(WCMPS_SOURCE_DIR) / "cases/zhou_1999", dir, fs::copy_options::recursive);
    std::ofstream(dir / "printed.toml") << r.output;
    const Result again = run("--case " + (dir / "printed.toml").string() + " --print-case");
    EXPECT_EQ(again.status, 0) << again.output;
    EXPECT_EQ(again.output, r.output);
}

// Issue 22, item 9: --help names the keys a restart may change, as restart_signature() does.
TEST(DambreakDry, HelpStatesWhichKeysARestartMayChange) {
    const Result r = run("--help");
    EXPECT_EQ(r.status, 0);
    std::string flat;  // CLI11 wraps the option texts
    for (const char c : r.output)
        if (c != '\n' && !(c == ' ' && !flat.empty() && flat.back() == ' ')) flat += c;
    EXPECT_NE(flat.find("Only time.end, case.description and the keys of [output], [reference] "
                        "and [oscillation] may differ from the checkpoint's case"),
              std::string::npos)
        << r.output;
    EXPECT_NE(flat.find("--list-keys=markdown"), std::string::npos) << r.output;
}

// Issue 22, item 9: docs/outputs.md documents every field a snapshot holds, with its unit.
TEST(DambreakDry, OutputsDocumentsEverySnapshotField) {
    const std::string doc = read(fs::path(WCMPS_SOURCE_DIR) / "docs/outputs.md");
    ASSERT_FALSE(doc.empty()) << "docs/outputs.md missing";
    const auto documented = [&doc](const wcmps::FieldInfo& f) {
        return doc.find("| `" + std::string(f.name) + "` | " + std::string(f.unit) + " |") !=
               std::string::npos;
    };
    int fields = 0;
    for (const wcmps::FieldInfo& f : wcmps::kRealFieldInfo) {
        if (f.role == wcmps::FieldRole::Scratch) continue;  // not written (io/snapshot_writer)
        EXPECT_TRUE(documented(f)) << f.name;
        ++fields;
    }
    for (const wcmps::FieldInfo& f : wcmps::kIntFieldInfo) {
        if (f.role == wcmps::FieldRole::Scratch) continue;
        EXPECT_TRUE(documented(f)) << f.name;
        ++fields;
    }
    EXPECT_GE(fields, 19);
    EXPECT_NE(doc.find("| `points` | m |"), std::string::npos);
}

// Issue 22, item 4: a checkpoint whose case folder has gone still continues the run; the
// references it named are dropped with a warning.
TEST(DambreakDry, RestartWhoseCaseFolderIsGoneContinuesWithAWarning) {
    const fs::path dir = scratch("mm_case");
    fs::remove_all(dir);
    fs::copy(fs::path(WCMPS_SOURCE_DIR) / "cases/martin_moyce_1952", dir,
             fs::copy_options::recursive);
    const fs::path out = scratch("mm_first"), cont = scratch("mm_cont");
    const std::string coarse =
        "--no-plots --quiet --set particles.spacing=0.005715 --set tank.truncate=false "
        "--set output.snapshots=false ";
    Result r = run(coarse + "--case " + (dir / "case.toml").string() +
                   " --set time.end=0.02 --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(nlohmann::json::parse(read(out / "summary.json"))["errors"].contains("front"));
    fs::remove_all(dir);
    r = run("--no-plots --quiet --restart " + (out / "checkpoint.h5").string() +
            " --set time.end=0.04 --out " + cont.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(
        r.output.find("dambreak_dry: warning: <checkpoint " + (out / "checkpoint.h5").string() +
                      ">: the case folder " + dir.string() +
                      " no longer exists: probes.front.reference, "
                      "probes.height.reference not read"),
        std::string::npos)
        << r.output;
    const auto j = nlohmann::json::parse(read(cont / "summary.json"));
    EXPECT_EQ(j["status"], "completed");
    EXPECT_NEAR(j["run"]["simulated_time_s"].get<double>(), 0.04, 1e-12);
    EXPECT_FALSE(j["errors"].contains("front"));
    EXPECT_FALSE(j["errors"].contains("height"));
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

namespace {
/// Every path below `dir` (to see that nothing changed).
std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> s;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        s.insert(fs::relative(e.path(), dir).string());
    return s;
}

/// The lines of a text.
std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
        v.push_back(l);
    return v;
}
}  // namespace

TEST(DambreakDry, OutNamingAPlaceItDidNotWriteIsRefusedAndNothingChanges) {
    const fs::path root = scratch("refuse_out");
    fs::create_directories(root / "d");
    std::ofstream(root / "d" / "keep") << "x\n";
    std::ofstream(root / "file") << "y\n";
    fs::create_directories(root / "mycase");
    const std::string case_text =
        "[case]\nname = \"mine\"\n[tank]\nlength = 2.0\nheight = 1.0\n[water.w]\n"
        "x_min = 0.0\nx_max = 1.2\ny_max = 0.6\n[particles]\nspacing = 0.04\n[time]\n"
        "end = 0.01\n";
    std::ofstream(root / "mycase" / "case.toml") << case_text;
    const auto before = listing(root);
    const std::string mine = "--case " + (root / "mycase/case.toml").string() + " ";
    struct Case {
        std::string out, expect;
    };
    for (const Case& c : std::vector<Case>{
             {(root / "d").string(), "was not written by wcmps"},
             {(root / "file").string(), "is not a folder"},
             {(root / "mycase").string(), "is the case folder"},
             {root.string(), "contains the case folder"},
             {"/", "is the root folder"},
             {"''", "the output folder's name is empty"},
         }) {
        const Result r = run(kFast + mine + "--set time.end=0.01 --out " + c.out);
        EXPECT_EQ(r.status, 2) << c.out << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.out << "\n" << r.output;
        EXPECT_NE(r.output.find("nothing was changed"), std::string::npos) << r.output;
    }
    // "." and ".." from inside the scratch folder: the working folder and its parent.
    for (const char* out : {".", "./", ".."}) {
        const std::string cmd = "cd " + root.string() + " && " + WCMPS_DAMBREAK_DRY + " " + kFast +
                                mine + "--set time.end=0.01 --out " + out + " 2>&1";
        const Result r = shell(cmd);
        EXPECT_EQ(r.status, 2) << out << "\n" << r.output;
        EXPECT_NE(r.output.find("working folder"), std::string::npos) << r.output;
    }
    EXPECT_EQ(listing(root), before);
    EXPECT_EQ(read(root / "d" / "keep"), "x\n");
    EXPECT_EQ(read(root / "mycase" / "case.toml"), case_text);
}

TEST(DambreakDry, AnInterruptedRunLeavesTheEarlierResultsAndGoesBesideThemWithItsCheckpoint) {
    const fs::path out = scratch("interrupted");
    ASSERT_EQ(run(kFast + "--set time.end=0.05 --out " + out.string()).status, 0);
    const std::string before = read(out / "summary.json");
    // A long run into the same folder, stopped by SIGTERM once its working folder has a
    // checkpoint.
    const std::string cmd =
        std::string(WCMPS_DAMBREAK_DRY) + " " + kFast +
        "--set time.end=20 --set tank.truncate=false --set output.checkpoint_steps=20 --out " +
        out.string() + " > " + (out.parent_path() / "interrupted.log").string() +
        " 2>&1 & p=$!; n=0; until ls " + out.parent_path().string() + "/." +
        out.filename().string() +
        ".partial-*/checkpoint.h5 >/dev/null 2>&1 || [ $n -gt 600 ]; do sleep 0.05; "
        "n=$((n+1)); done; kill -TERM $p; wait $p; echo status=$?";
    const std::string text = shell(cmd).output;
    EXPECT_NE(text.find("status=5"), std::string::npos) << text;
    const std::string log = read(out.parent_path() / "interrupted.log");
    const fs::path kept = out.string() + ".interrupted";
    EXPECT_NE(log.find("interrupted by signal 15"), std::string::npos) << log;
    EXPECT_NE(log.find(kept.string()), std::string::npos) << log;
    EXPECT_NE(log.find("are untouched"), std::string::npos) << log;
    EXPECT_NE(log.find("--restart " + kept.string() + "/checkpoint.h5"), std::string::npos) << log;
    EXPECT_EQ(read(out / "summary.json"), before) << "the interrupted run replaced the results";
    ASSERT_TRUE(fs::exists(kept / "checkpoint.h5"));
    const auto j = nlohmann::json::parse(read(kept / "summary.json"));
    EXPECT_EQ(j["status"], "interrupted");
    // Its checkpoint continues it, into the output folder.
    const wcmps::io::Checkpoint c = wcmps::io::read_checkpoint((kept / "checkpoint.h5").string());
    const Result r = run("--restart " + (kept / "checkpoint.h5").string() +
                         " --no-plots --quiet --set time.end=" + std::to_string(c.time + 0.005) +
                         " --out " + out.string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(read(out / "summary.json"), before);
}

TEST(DambreakDry, ResultsThatCannotBeWrittenExitWith4NamingThePathAndTheError) {
    // A file-size limit of 64 kB (ulimit -f, SIGXFSZ ignored so that the write fails with EFBIG
    // instead of killing the process): the first snapshot cannot be written.
    const fs::path out = scratch("unwritable");
    ASSERT_EQ(run(kFast + "--set time.end=0.02 --set output.snapshots=false --out " + out.string())
                  .status,
              0);
    const std::string before = read(out / "summary.json");
    const std::string cmd = "trap '' XFSZ; ulimit -f 64; exec " + std::string(WCMPS_DAMBREAK_DRY) +
                            " " + kFast + "--set time.end=0.02 --out " + out.string() + " 2>&1";
    const Result r = shell("sh -c \"" + cmd + "\"");
    const std::string& text = r.output;
    EXPECT_EQ(r.status, 4) << text;
    EXPECT_NE(text.find("cannot write the results"), std::string::npos) << text;
    EXPECT_NE(text.find("File too large"), std::string::npos) << text;
    EXPECT_NE(text.find("snapshots/snap_00000.h5"), std::string::npos) << text;
    EXPECT_EQ(lines(text).size(), 1u) << text;
    EXPECT_EQ(read(out / "summary.json"), before);
}

TEST(DambreakDry, EveryFailingExitPrintsOneLineSayingWhy) {
    const fs::path out = scratch("one_line");
    // 2: a bad value, an unknown option; 3: a blow-up. (4 and 5: the tests above.)
    for (const auto& [args, status] : std::vector<std::pair<std::string, int>>{
             {"--set time.end=-1", 2},
             {"--bogus-option", 2},
             {"--set eos.sound_speed=1 --set time.end=2 --out " + out.string(), 3},
         }) {
        const Result r = run(kFast + args);
        EXPECT_EQ(r.status, status) << args << "\n" << r.output;
        const auto l = lines(r.output);
        ASSERT_EQ(l.size(), 1u) << args << "\n" << r.output;
        EXPECT_EQ(l[0].rfind("dambreak_dry: ", 0), 0u) << l[0];
    }
}

TEST(DambreakDry, ImpossibleResourcesAreRefusedBeforeAnythingIsAllocated) {
    // A water area of 1.2e10 particles (19.8 m x 19.8 m at l0 = 0.18 mm).
    const fs::path big = scratch("big.toml");
    std::ofstream(big) << "[case]\nname = \"big\"\n[tank]\nlength = 20.0\nheight = 20.0\n"
                          "[water.w]\nx_min = 0.0\nx_max = 19.8\ny_max = 19.8\n"
                          "[particles]\nspacing = 1.8e-4\n[time]\nend = 1e-4\n";
    struct Case {
        std::string args, key;
    };
    for (const Case& c : std::vector<Case>{
             {"--case " + big.string(), "key 'particles.spacing'"},
             {"--set time.end=1e9", "key 'time.end'"},
             {"--set time.dt_max=1e-12", "key 'time.dt_max'"},
             {"--set output.snapshot_interval=1e-9", "key 'output.snapshot_interval'"},
             {"--set output.probe_interval=1e-12", "key 'output.probe_interval'"},
             {"--set limits.max_memory=1e6", "limits.max_memory"},
         }) {
        const fs::path out = scratch("impossible");
        const Result r = run("--no-plots --quiet " + c.args + " --out " + out.string());
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.key), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_EQ(lines(r.output).size(), 1u) << r.output;
        EXPECT_FALSE(fs::exists(out)) << c.args;
    }
}

TEST(DambreakDry, TheBannerStatesTheEstimatesAndWarnsOfMoreThreadsThanCores) {
    const std::string args =
        " --no-plots --set particles.spacing=0.04 --set time.end=0.002 --out " +
        scratch("banner").string() + " 2>&1";
    auto output = [](const std::string& cmd) {
        const Result r = shell(cmd);
        EXPECT_EQ(r.status, 0) << r.output;
        return r.output;
    };
    cpu_set_t set;
    CPU_ZERO(&set);
    ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
    const int cores = CPU_COUNT(&set);
    std::string text = output("env -u OMP_NUM_THREADS " + std::string(WCMPS_DAMBREAK_DRY) + args);
    EXPECT_NE(text.find("  " + std::to_string(cores) + (cores == 1 ? " thread" : " threads") +
                        " (OMP_NUM_THREADS unset"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("memory: about "), std::string::npos) << text;
    EXPECT_NE(text.find("output: about "), std::string::npos) << text;
    EXPECT_NE(text.find(" free in "), std::string::npos) << text;
    EXPECT_EQ(text.find("warning: more threads than cores"), std::string::npos) << text;
    text = output("OMP_NUM_THREADS=" + std::to_string(4 * cores) + " " +
                  std::string(WCMPS_DAMBREAK_DRY) + args);
    EXPECT_NE(text.find("warning: more threads than cores"), std::string::npos) << text;
    EXPECT_NE(text.find("set OMP_NUM_THREADS=" + std::to_string(cores)), std::string::npos) << text;
}

TEST(DambreakDry, MemoryEstimateBoundsTheMeasuredPeak) {
    // The banner's estimate (engine/driver/resources.cpp) against the peak resident size of the run
    // (getrusage of the child): never below it, at most 1.5 times it (measured 1.32 x at
    // 31,700 particles, where the process's own 32 MB weigh most; 1.03-1.27 x above 10^5).
    for (const std::string& sets :
         {std::string("--set particles.spacing=0.005"), std::string("--set particles.spacing=0.005 "
                                                                    "--set solver.method=iisph")}) {
        const fs::path out = scratch("memory");
        const std::string args = "--no-plots --quiet " + sets +
                                 " --set time.end=0.002 --set output.checkpoint_steps=2 --out " +
                                 out.string();
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            execl("/bin/sh", "sh", "-c", (std::string(WCMPS_DAMBREAK_DRY) + " " + args).c_str(),
                  static_cast<char*>(nullptr));
            _exit(127);
        }
        int status = 0;
        rusage ru{};
        ASSERT_EQ(wait4(pid, &status, 0, &ru), pid);
        ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << sets;
        const double measured = static_cast<double>(ru.ru_maxrss) * 1024;
        std::vector<std::string> kv;
        std::istringstream in(sets);
        for (std::string w; in >> w;)
            if (w != "--set") kv.push_back(w);
        kv.push_back("time.end=0.002");
        const wcmps::CaseConfig cfg =
            wcmps::load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml", kv);
        const double estimate = wcmps::estimate_resources(cfg).memory_bytes;
        EXPECT_GE(estimate, measured) << sets;
        EXPECT_LE(estimate, 1.5 * measured) << sets;
    }
}

TEST(DambreakDry, PrintCaseShowsTheDerivedValuesOfTheBanner) {
    const Result r = run("--print-case --set particles.spacing=0.02");
    ASSERT_EQ(r.status, 0) << r.output;
    // As comments after the keys: c0 (set by the Zhou case), the time-step bound
    // C l0 / c0 = 0.85 * 0.02 / 35 = 4.857e-4 s and the particle count.
    EXPECT_NE(r.output.find("# Derived from the keys above"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("#   c0 = 35 m/s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("dt <= 0.0004857 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("#   about 1800 fluid"), std::string::npos) << r.output;
    // Without eos.sound_speed it is derived: 20 sqrt(g H) = 20 sqrt(9.81 * 0.6) = 48.52 m/s.
    const fs::path c = scratch("no_c0.toml");
    std::ofstream(c) << "[case]\nname = \"c\"\n[tank]\nlength = 2.0\nheight = 1.0\n"
                        "[water.w]\nx_min = 0.0\nx_max = 1.2\ny_max = 0.6\n"
                        "[particles]\nspacing = 0.02\n[time]\nend = 1.0\n";
    const Result d = run("--print-case --case " + c.string());
    EXPECT_NE(d.output.find("#   c0 = 48.52 m/s (derived"), std::string::npos) << d.output;
}
