// SPDX-License-Identifier: MIT
// Golden runs (issue 23): the sha256 of probes.csv and of the final snapshot's fields for a fixed
// set of short runs, recorded in tests/baselines/golden_runs.txt. A restructuring that keeps
// the behaviour keeps every hash; a change that alters results (on purpose: a fix, a new
// default) changes the hashes it touches, and the commit that records them again
// (WCMPS_RECORD_GOLDEN=1 ctest --test-dir build/release -R Golden -j1: one at a time, both tests
// write the one file) says which changed, why and by how much.
// The set: the Zhou case as shipped (quiet preset) and with remedies.preset = none, in the
// default precision and in double, implicit MPS and IISPH, each to 0.5 s; every case folder at the
// coarsest resolution of the validation (tools/run_validation.sh) to 0.5 s (Martin & Moyce to its
// end, 0.48 s). Bitwise: the hashes hold for this build on this machine kind (GCC 12, -march=native
// on AVX-512, any thread count: Threads.* checks that); another compiler or instruction set changes
// the last bits of every run.
#include "engine/case/loader.hpp"
#include "engine/driver/run.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "tests/support/files.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace wcmps {

namespace {

struct GoldenRun {
    std::string name;
    std::string case_file;  // relative to cases/
    std::vector<std::string> sets;
};

const std::vector<std::string> kOut{"output.checkpoint_wall_interval=0",
                                    "output.snapshot_interval=0.25"};

const std::vector<GoldenRun> kMethodRuns{
    {"zhou_quiet", "zhou_1999/case.toml", {"time.end=0.5"}},
    {"zhou_plain",
     "zhou_1999/case.toml",
     {"time.end=0.5", "remedies.preset=none", "time.courant=0.25"}},
    // The two above in the engine's default precision (single: solver.precision = "auto"),
    // these two in double.
    {"zhou_quiet_double", "zhou_1999/case.toml", {"time.end=0.5", "solver.precision=double"}},
    {"zhou_plain_double",
     "zhou_1999/case.toml",
     {"time.end=0.5", "remedies.preset=none", "time.courant=0.25", "solver.precision=double"}},
    {"zhou_mps", "zhou_1999/case.toml", {"time.end=0.5", "solver.method=mps", "time.courant=0.25"}},
    {"zhou_iisph",
     "zhou_1999/case.toml",
     {"time.end=0.5", "solver.method=iisph", "time.courant=0.25"}},
};
const std::vector<GoldenRun> kCaseRuns{
    {"zhou_l0_0.015", "zhou_1999/case.toml", {"time.end=0.5", "particles.spacing=0.015"}},
    {"martin_moyce_a20", "martin_moyce_1952/case.toml", {"particles.spacing=0.0028575"}},
    {"larocque_h0.25_l0_0.02",
     "larocque_2013/case.toml",
     {"time.end=0.5", "particles.spacing=0.02", "probes.surface.times=[0.5]",
      "probes.velocity.times=[0.5]"}},
    {"larocque_h0.35_l0_0.02",
     "larocque_2013/case_h035.toml",
     {"time.end=0.5", "particles.spacing=0.02", "probes.surface.times=[0.5]",
      "probes.velocity.times=[0.5]"}},
    {"janosi_l0_0.005",
     "janosi_2004/case.toml",
     {"time.end=0.5", "particles.spacing=0.005", "probes.surface.times=[0.2, 0.4]"}},
    {"still_tank", "still_tank/case.toml", {"time.end=0.5"}},
};

fs::path baseline_file() {
    return fs::path(WCMPS_SOURCE_DIR) / "tests/baselines/golden_runs.txt";
}

/// sha256 of a file, by coreutils' sha256sum.
std::string sha256(const fs::path& file) {
    FILE* p = popen(("sha256sum '" + file.string() + "'").c_str(), "r");
    std::array<char, 128> buf{};
    std::string out;
    if (p && fgets(buf.data(), buf.size(), p)) out = buf.data();
    if (p) pclose(p);
    return out.substr(0, out.find(' '));
}

herr_t collect(hid_t, const char* name, const H5L_info_t*, void* data) {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
}

/// The final snapshot's datasets, by name, as doubles in one file (HDF5 files themselves carry
/// time stamps), and its sha256.
std::string snapshot_hash(const fs::path& dir, const fs::path& scratch_file) {
    std::vector<fs::path> snaps;
    for (const auto& e : fs::directory_iterator(dir / "snapshots"))
        if (e.path().extension() == ".h5") snaps.push_back(e.path());
    if (snaps.empty()) return "none";
    std::sort(snaps.begin(), snaps.end());
    std::vector<std::string> names;
    const hid_t f = H5Fopen(snaps.back().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    H5Literate(f, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, collect, &names);
    H5Fclose(f);
    std::sort(names.begin(), names.end());
    std::ofstream out(scratch_file, std::ios::binary);
    for (const std::string& n : names) {
        const std::vector<double> v = io::read_snapshot_field(snaps.back().string(), n);
        out << n << '\n';
        out.write(reinterpret_cast<const char*>(v.data()),
                  static_cast<std::streamsize>(v.size() * sizeof(double)));
    }
    out.close();
    return sha256(scratch_file);
}

std::map<std::string, std::string> read_baseline() {
    std::map<std::string, std::string> m;
    std::istringstream in(test::read_text(baseline_file()));
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        const auto sp = line.find(' ', line.find(' ') + 1);  // "<run> <what>" <sha256>
        m[line.substr(0, sp)] = line.substr(sp + 1);
    }
    return m;
}

/// Runs the set and compares (or, with WCMPS_RECORD_GOLDEN=1, records) the hashes.
void check(const std::vector<GoldenRun>& runs, const std::string& tag) {
    const bool record = std::getenv("WCMPS_RECORD_GOLDEN") != nullptr;
    const auto baseline = read_baseline();
    std::ostringstream recorded;
    for (const GoldenRun& g : runs) {
        std::vector<std::string> sets = g.sets;
        sets.insert(sets.end(), kOut.begin(), kOut.end());
        const CaseConfig c =
            load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/" + g.case_file, sets);
        const fs::path out = test::scratch_root("wcmps_golden") / g.name;
        RunOptions o;
        o.out_dir = out.string();
        o.quiet = true;
        const RunResult r = run_case(c, o);
        ASSERT_EQ(r.exit_code, kExitOk) << g.name << ": " << r.message;
        const std::string probes = sha256(out / "probes.csv");
        const std::string snap = snapshot_hash(out, out.string() + ".fields");
        recorded << g.name << " probes " << probes << "\n"
                 << g.name << " snapshot " << snap << "\n";
        if (record) continue;
        const auto p = baseline.find(g.name + " probes"), s = baseline.find(g.name + " snapshot");
        ASSERT_NE(p, baseline.end()) << g.name << ": not in " << baseline_file();
        ASSERT_NE(s, baseline.end()) << g.name << ": not in " << baseline_file();
        EXPECT_EQ(probes, p->second) << g.name << ": probes.csv changed";
        EXPECT_EQ(snap, s->second) << g.name << ": the final snapshot changed";
    }
    if (!record) return;
    // Record: replace this set's lines, keep the others'.
    std::map<std::string, std::string> all = baseline;
    std::istringstream in(recorded.str());
    for (std::string line; std::getline(in, line);) {
        const auto sp1 = line.find(' '), sp2 = line.find(' ', sp1 + 1);
        all[line.substr(0, sp2)] = line.substr(sp2 + 1);
    }
    std::ofstream f(baseline_file());
    f << "# Golden runs (tests/engine/golden_runs_test.cpp): <run> probes|snapshot <sha256>.\n"
      << "# Recorded with WCMPS_RECORD_GOLDEN=1; the commit that records them says why.\n";
    for (const auto& [k, v] : all)
        f << k << " " << v << "\n";
    std::printf("recorded the %s hashes in %s\n", tag.c_str(), baseline_file().c_str());
}

}  // namespace

TEST(GoldenRuns, EachMethodOnTheZhouCaseKeepsItsHashes) {
    check(kMethodRuns, "method");
}

TEST(GoldenRuns, EveryCaseFolderAtItsCoarsestResolutionKeepsItsHashes) {
    check(kCaseRuns, "case");
}

}  // namespace wcmps
