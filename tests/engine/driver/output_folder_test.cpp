// SPDX-License-Identifier: MIT
// The output folder's rule (engine/driver/output_folder.hpp): the program replaces only a folder
// that it wrote itself; everything else is refused before anything on disk is touched.
#include "engine/driver/output_folder.hpp"

#include "tests/support/files.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace wcmps {

namespace {
fs::path scratch(const std::string& name) {
    const fs::path p = test::scratch_root("wcmps_outdir") / name;
    fs::create_directories(p);
    return p;
}

std::string read(const fs::path& p) {
    return test::read_text(p);
}

/// Every path below `dir`, recursively (to see that nothing changed).
std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> s;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        s.insert(fs::relative(e.path(), dir).string());
    return s;
}

/// A complete run's folder, as OutputFolder leaves it after commit().
void complete_run(const fs::path& out) {
    OutputFolder f(out.string(), {}, "test\n");
    std::ofstream(f.staging() / "summary.json") << "{}\n";
    std::ofstream(f.staging() / "snapshots/snap_00000.h5") << "h5";
    f.commit();
}

std::string refusal(const std::string& out,
                    const std::vector<std::pair<fs::path, std::string>>& keep = {}) {
    try {
        OutputFolder f(out, keep, "test\n");
        f.discard();
    } catch (const OutputRefused& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(OutputFolder, AFolderOfTheUsersIsRefusedAndLeftAsItWas) {
    const fs::path root = scratch("foreign");
    const fs::path d = root / "d";
    fs::create_directories(d);
    std::ofstream(d / "keep") << "x\n";
    const auto before = listing(root);
    const std::string msg = refusal(d.string());
    EXPECT_NE(msg.find(d.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("not written by wcmps"), std::string::npos) << msg;
    EXPECT_EQ(listing(root), before) << "something was created or removed beside it";
    EXPECT_EQ(read(d / "keep"), "x\n");
}

TEST(OutputFolder, RootWorkingFolderItsParentHomeAndTheCaseFolderAreRefused) {
    const fs::path root = scratch("special");
    const fs::path cases = root / "cases" / "mine";
    fs::create_directories(cases);
    std::ofstream(cases / "case.toml") << "[case]\n";
    const fs::path cwd = fs::current_path();
    fs::current_path(root);
    const std::vector<std::pair<fs::path, std::string>> keep{{cases, "the case folder"}};
    const auto before = listing(root);
    EXPECT_NE(refusal("/", keep).find("is the root folder"), std::string::npos);
    EXPECT_NE(refusal(".", keep).find("is the working folder"), std::string::npos);
    EXPECT_NE(refusal("./", keep).find("is the working folder"), std::string::npos);
    EXPECT_NE(refusal("..", keep).find("contains the working folder"), std::string::npos);
    EXPECT_NE(refusal(cases.string(), keep).find("is the case folder"), std::string::npos);
    EXPECT_NE(refusal((root / "cases").string(), keep).find("contains the case folder"),
              std::string::npos);
    if (const char* home = std::getenv("HOME"); home && *home) {
        EXPECT_NE(refusal(home, keep).find("the home folder"), std::string::npos);
    }
    fs::current_path(cwd);
    EXPECT_EQ(listing(root), before);
    EXPECT_EQ(read(cases / "case.toml"), "[case]\n");
}

TEST(OutputFolder, AFileOrASymbolicLinkIsRefused) {
    const fs::path root = scratch("file");
    std::ofstream(root / "f") << "data\n";
    fs::create_directories(root / "real");
    fs::create_directory_symlink(root / "real", root / "link");
    EXPECT_NE(refusal((root / "f").string()).find("is not a folder"), std::string::npos);
    EXPECT_NE(refusal((root / "link").string()).find("symbolic link"), std::string::npos);
    EXPECT_EQ(read(root / "f"), "data\n");
    EXPECT_TRUE(fs::is_symlink(root / "link"));
}

TEST(OutputFolder, ItsOwnFolderIsReplacedOnlyWhileItHoldsNothingElse) {
    const fs::path root = scratch("own");
    const fs::path out = root / "run";
    complete_run(out);
    EXPECT_TRUE(fs::exists(out / kOutputMarker));
    complete_run(out);  // replaced: ours
    std::ofstream(out / "notes.txt") << "mine\n";
    const std::string msg = refusal(out.string());
    EXPECT_NE(msg.find("notes.txt"), std::string::npos) << msg;
    EXPECT_EQ(read(out / "notes.txt"), "mine\n");
    fs::remove(out / "notes.txt");
    fs::create_directories(out / "snapshots" / "sub");  // a folder inside one of ours
    EXPECT_NE(refusal(out.string()).find("snapshots/sub"), std::string::npos);
}

TEST(OutputFolder, AnEmptyFolderMayBeUsedAndTrailingSeparatorsNameTheSameFolder) {
    const fs::path root = scratch("empty");
    fs::create_directories(root / "e");
    {
        OutputFolder f((root / "e/").string(), {}, "test\n");
        EXPECT_EQ(f.final_dir(), root / "e");
        EXPECT_EQ(f.staging().parent_path(), root);
        EXPECT_EQ(f.staging().filename().string().rfind(".e.partial-", 0), 0u);
        f.commit();
    }
    EXPECT_TRUE(fs::exists(root / "e" / kOutputMarker));
    for (const auto& e : fs::directory_iterator(root))
        EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
}

TEST(OutputFolder, FailedAndInterruptedFoldersGoBesideAndLeaveEarlierResults) {
    const fs::path root = scratch("beside");
    const fs::path out = root / "run";
    complete_run(out);
    const std::string earlier = read(out / "summary.json");
    {
        OutputFolder f(out.string(), {}, "test\n");
        std::ofstream(f.staging() / "summary.json") << "{\"status\": \"interrupted\"}\n";
        EXPECT_EQ(f.keep_as(".interrupted"), root / "run.interrupted");
    }
    EXPECT_EQ(read(out / "summary.json"), earlier);
    EXPECT_TRUE(fs::exists(root / "run.interrupted" / kOutputMarker));
    // A user's own folder named like one of them is refused up front.
    fs::create_directories(root / "run.failed");
    std::ofstream(root / "run.failed" / "x") << "x";
    EXPECT_NE(refusal(out.string()).find("run.failed"), std::string::npos);
    EXPECT_TRUE(fs::exists(root / "run.failed" / "x"));
}

TEST(OutputFolder, AFolderOfAnEarlierVersionWithoutTheMarkerIsRecognised) {
    const fs::path root = scratch("legacy");
    const fs::path out = root / "run";
    fs::create_directories(out / "snapshots");
    std::ofstream(out / "summary.json") << R"({"engine": {"name": "wcmps"}})";
    std::ofstream(out / "probes.csv") << "t_s\n";
    EXPECT_EQ(refusal(out.string()), "");
    std::ofstream(out / "summary.json") << R"({"engine": {"name": "other"}})";
    EXPECT_NE(refusal(out.string()).find("not written by wcmps"), std::string::npos);
}

}  // namespace wcmps
