// SPDX-License-Identifier: MIT
/// \file
/// \brief The output folder of a run and the rule that protects everything else on disk.
///
/// A run writes into a staging folder beside the output folder and moves it into place only
/// when complete; a failed run is kept as `<out>.failed`, an interrupted one as
/// `<out>.interrupted` (with its checkpoint), and the earlier results stay untouched in both
/// cases. The program replaces only a folder that it wrote itself: one that holds its marker
/// file (`.wcmps-output`) and nothing but the files a run writes. Everything else (a folder of
/// the user's, a file, a symbolic link, the case folder or a folder containing it, `/`, the
/// working folder or one above it, the home folder) is refused before anything is touched.
#pragma once

#include "engine/io/atomic_file.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace wcmps {

/// `--out` names a place the program may not write (exit status 2). Nothing was changed.
struct OutputRefused : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Name of the marker file in every folder a run writes.
inline constexpr const char* kOutputMarker = ".wcmps-output";

/// Throws OutputRefused if `dir` exists and may not be replaced: it is not a folder (a file, a
/// symbolic link, ...), or a non-empty folder without the marker, or holds an entry that a run
/// does not write. `what` names the folder's role in the message ("the output folder").
void check_replaceable(const std::filesystem::path& dir, const std::string& what);

class OutputFolder {
  public:
    /// Checks `out` (and the `.failed`/`.interrupted` folders beside it) against the rule above
    /// and creates the staging folder with its marker. `protected_dirs` are folders that `out`
    /// may neither be nor contain (the case folder, the checkpoint's folder, ...), in addition
    /// to `/`, the working folder and the home folder. Throws OutputRefused or OutputError.
    /// Each protected folder comes with the words that name it in a refusal ("the case
    /// folder").
    OutputFolder(const std::string& out,
                 const std::vector<std::pair<std::filesystem::path, std::string>>& protected_dirs,
                 const std::string& marker_text);
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    const std::filesystem::path& staging() const { return staging_; }
    const std::filesystem::path& final_dir() const { return final_; }
    /// `<out><suffix>`, e.g. `<out>.failed`.
    std::filesystem::path sibling(const std::string& suffix) const;

    /// Moves the staging folder to the output folder; earlier results there are removed only
    /// once the new ones are in place.
    void commit();
    /// Moves the staging folder to `<out><suffix>` (".failed", ".interrupted"), replacing an
    /// earlier one of the program's; the output folder is not touched. Returns the path.
    std::filesystem::path keep_as(const std::string& suffix);
    /// Removes the staging folder (a run that ended before it produced anything: set-up
    /// interrupted, a checkpoint that does not fit). Otherwise the staging folder is never
    /// removed by the program unless it was moved into place.
    void discard();

  private:
    void move_into(const std::filesystem::path& target);

    std::filesystem::path final_, staging_;
    bool done_ = false;
};

}  // namespace wcmps
