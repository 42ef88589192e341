// SPDX-License-Identifier: MIT
/// \file
/// \brief The scratch folder of a test process: <temp>/<prefix>_<pid>, removed when the
/// process's tests end. The runs of the suite write snapshots there (about 180 MB for the app
/// tests), which would otherwise pile up with every run. WCMPS_KEEP_SCRATCH=1 keeps it.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>

namespace wcmps::test {

class RemoveAtExit : public ::testing::Environment {
  public:
    explicit RemoveAtExit(std::filesystem::path root) : root_(std::move(root)) {}
    void TearDown() override {
        if (std::getenv("WCMPS_KEEP_SCRATCH")) return;
        std::error_code ec;  // best effort: a folder that cannot be removed fails no test
        std::filesystem::remove_all(root_, ec);
    }

  private:
    std::filesystem::path root_;
};

/// The process's scratch folder, created on first use (one prefix per test program: the first
/// call's prefix names it).
inline const std::filesystem::path& scratch_root(const std::string& prefix) {
    static const std::filesystem::path root = [&prefix] {
        const auto p =
            std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(getpid()));
        std::filesystem::create_directories(p);
        ::testing::AddGlobalTestEnvironment(new RemoveAtExit(p));  // gtest owns it
        return p;
    }();
    return root;
}

}  // namespace wcmps::test
