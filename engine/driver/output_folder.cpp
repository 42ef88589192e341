// SPDX-License-Identifier: MIT
#include "engine/driver/output_folder.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <pwd.h>
#include <set>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace wcmps {

namespace {

/// The output folder as an absolute, normal path without a trailing separator ("out/" and
/// "out/." name "out"; "." names the working folder itself).
fs::path normal_target(const std::string& out) {
    if (out.empty()) throw OutputRefused("--out: the output folder's name is empty");
    fs::path p = fs::absolute(fs::path(out)).lexically_normal();
    while (p.has_relative_path() && p.filename().empty())
        p = p.parent_path();
    return p;
}

/// Symbolic links resolved where the path exists (what the file system would touch).
fs::path resolved(const fs::path& p) {
    std::error_code ec;
    fs::path r = fs::weakly_canonical(p, ec);
    return ec ? p : r;
}

/// True if `inner` is `outer` or lies inside it (both absolute and normal).
bool within(const fs::path& inner, const fs::path& outer) {
    auto i = inner.begin();
    for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
        if (o->empty()) continue;  // a trailing separator
        if (i == inner.end() || *i != *o) return false;
    }
    return true;
}

std::string home_folder() {
    if (const char* h = std::getenv("HOME"); h && *h) return h;
    if (const passwd* pw = getpwuid(getuid()); pw && pw->pw_dir) return pw->pw_dir;
    return "";
}

bool has_suffix(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Whether `name` is a file that a run writes at the top of its folder, or one of the folders
/// it writes (whose contents are checked by `known_in`).
bool known_top(const std::string& name) {
    static const std::set<std::string> files{
        "probes.csv",   "summary.json",  "case.toml",  "particles.xdmf", "checkpoint.h5",
        "analytic.csv", "particles.csv", "scene.json", "scene.png"};  // the last three: a preview's
                                                                      // (preview.hpp)
    std::string base = name;
    if (has_suffix(base, ".tmp")) base.resize(base.size() - 4);  // a write that was cut
    return files.count(base) > 0;
}

/// The extension of the files a run writes in its sub-folder `dir` ("" if it writes none).
std::string known_extension(const std::string& dir) {
    if (dir == "snapshots") return ".h5";
    if (dir == "profiles") return ".csv";
    if (dir == "plots") return ".png";
    return "";
}

/// What a folder holds, in one pass: whether it is empty, whether it has the marker, and the
/// first entry (relative name) that a run does not write ("" if none).
struct Contents {
    bool empty = true;
    bool marker = false;
    std::string foreign;
};

Contents contents(const fs::path& dir) {
    Contents c;
    for (const auto& e : fs::directory_iterator(dir)) {
        c.empty = false;
        const std::string name = e.path().filename().string();
        if (name == kOutputMarker) {
            c.marker = true;
            continue;
        }
        if (!c.foreign.empty()) continue;
        const fs::file_status st = e.symlink_status();
        if (fs::is_regular_file(st) && known_top(name)) continue;
        const std::string ext = known_extension(name);
        if (fs::is_directory(st) && !ext.empty()) {
            for (const auto& f : fs::directory_iterator(e.path())) {
                std::string fname = f.path().filename().string();
                if (has_suffix(fname, ".tmp")) fname.resize(fname.size() - 4);
                if (!fs::is_regular_file(f.symlink_status()) || !has_suffix(fname, ext)) {
                    c.foreign = name + "/" + f.path().filename().string();
                    break;
                }
            }
            continue;
        }
        c.foreign = name;
    }
    return c;
}

/// An output folder of an earlier engine version, written before the marker existed: its
/// summary.json says it was written by wcmps.
bool legacy_output(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    if (!in) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        return j.at("engine").at("name") == "wcmps";
    } catch (const std::exception&) {
        return false;
    }
}

/// A name beside `base` that does not exist yet: `base`, else `base-1`, `base-2`, ...
fs::path unused(const fs::path& base) {
    std::error_code ec;
    fs::path p = base;
    for (int k = 1; fs::exists(fs::symlink_status(p, ec)); ++k)
        p = base.string() + "-" + std::to_string(k);
    return p;
}

}  // namespace

void check_replaceable(const fs::path& dir, const std::string& what) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(dir, ec);
    if (!fs::exists(st)) return;
    const std::string at = what + " " + dir.string();
    if (fs::is_symlink(st))
        throw OutputRefused(at + " is a symbolic link: name the folder it points to, or another");
    if (!fs::is_directory(st))
        throw OutputRefused(at + " exists and is not a folder; nothing was changed");
    Contents c;
    try {
        c = contents(dir);
    } catch (const fs::filesystem_error& e) {
        throw OutputRefused(at + " cannot be read (" + e.code().message() +
                            "); nothing was changed");
    }
    if (c.empty) return;
    if (!c.marker && !legacy_output(dir))
        throw OutputRefused(at +
                            " exists and was not written by wcmps (it has no .wcmps-output "
                            "marker): choose another --out, or move it away yourself; nothing "
                            "was changed");
    if (!c.foreign.empty())
        throw OutputRefused(at + " holds '" + c.foreign +
                            "', which a wcmps run does not write: move it out of the folder "
                            "first (the run would replace the folder); nothing was changed");
}

OutputFolder::OutputFolder(const std::string& out,
                           const std::vector<std::pair<fs::path, std::string>>& protected_dirs,
                           const std::string& marker_text) {
    final_ = normal_target(out);
    const fs::path target = resolved(final_);
    std::vector<std::pair<fs::path, std::string>> keep{{"/", "the root folder"}};
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    if (!ec) keep.emplace_back(cwd, "the working folder");
    if (const std::string h = home_folder(); !h.empty()) keep.emplace_back(h, "the home folder");
    for (const auto& [p, what] : protected_dirs)
        if (!p.empty()) keep.emplace_back(p, what + " " + p.string());
    for (const auto& [p, what] : keep) {
        const fs::path r = resolved(fs::absolute(p).lexically_normal());
        if (within(r, target))
            throw OutputRefused("--out " + out + ": refusing to write there: it " +
                                (r == target ? "is " : "contains ") + what +
                                "; nothing was changed");
    }
    check_replaceable(final_, "--out: the output folder");
    for (const char* s : {".failed", ".interrupted"})
        check_replaceable(sibling(s), "--out: the folder");

    const fs::path parent = final_.parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw_output_error("cannot create the folder " + parent.string(), ec);
    staging_ = unused(parent /
                      ("." + final_.filename().string() + ".partial-" + std::to_string(getpid())));
    if (!fs::create_directory(staging_, ec) || ec)
        throw_output_error("cannot create the working folder " + staging_.string(),
                           ec ? ec : std::make_error_code(std::errc::file_exists));
    fs::create_directory(staging_ / "snapshots", ec);
    if (ec) throw_output_error("cannot create " + (staging_ / "snapshots").string(), ec);
    std::ofstream m(staging_ / kOutputMarker);
    m << marker_text;
    m.close();
    if (!m) throw OutputError("cannot write " + (staging_ / kOutputMarker).string());
}

fs::path OutputFolder::sibling(const std::string& suffix) const {
    return final_.parent_path() / (final_.filename().string() + suffix);
}

void OutputFolder::move_into(const fs::path& target) {
    // Checked again: the folder may have changed while the run went on.
    check_replaceable(target, "the folder");
    std::error_code ec;
    fs::path old;
    if (fs::exists(fs::symlink_status(target, ec))) {
        old = unused(target.parent_path() /
                     ("." + target.filename().string() + ".old-" + std::to_string(getpid())));
        fs::rename(target, old, ec);
        if (ec) throw_output_error("cannot move the earlier " + target.string() + " aside", ec);
    }
    fs::rename(staging_, target, ec);
    if (ec) {
        std::error_code back;
        if (!old.empty()) fs::rename(old, target, back);
        throw_output_error("cannot move " + staging_.string() + " to " + target.string(), ec);
    }
    done_ = true;
    if (!old.empty()) fs::remove_all(old, ec);  // the earlier results, checked to be ours
}

void OutputFolder::commit() {
    move_into(final_);
}

fs::path OutputFolder::keep_as(const std::string& suffix) {
    const fs::path target = sibling(suffix);
    move_into(target);
    return target;
}

void OutputFolder::discard() {
    std::error_code ec;
    if (!done_) fs::remove_all(staging_, ec);
    done_ = true;
}

}  // namespace wcmps
