// SPDX-License-Identifier: MIT
#include "apps/common/app_main.hpp"

#include "engine/case/loader.hpp"
#include "engine/case/schema.hpp"
#include "engine/driver/output_folder.hpp"
#include "engine/driver/preview.hpp"
#include "engine/driver/resources.hpp"
#include "engine/driver/run.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/simulation.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace wcmps::app {

namespace {
/// Run `script` of tools/ on `args` with the plotting Python: its exit status, -1 if the
/// interpreter or the script is missing or cannot be started.
int run_tool(const std::string& script, std::vector<std::string> args) {
    const std::string path = std::string(WCMPS_TOOLS_DIR) + "/" + script;
    if (!std::filesystem::exists(path) || !std::filesystem::exists(WCMPS_PYTHON)) return -1;
    args.insert(args.begin(), {WCMPS_PYTHON, path});
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Run tools/plot_run.py on the output folder; plotting problems never fail the run.
void draw_plots(const std::string& out_dir, bool quiet) {
    std::vector<std::string> args{out_dir};
    if (quiet) args.emplace_back("--quiet");
    const int status = run_tool("plot_run.py", args);
    if (status < 0)
        std::cerr << "wcmps: plots skipped (" << WCMPS_PYTHON << " or tools/plot_run.py not "
                  << "found, or it could not start)\n";
    else if (status != 0)
        std::cerr << "wcmps: plotting failed (the results themselves are complete)\n";
}
}  // namespace

namespace {
/// Run tools/preview_scene.py on a preview folder (true if it drew the picture).
bool draw_preview(const std::string& dir) {
    return run_tool("preview_scene.py", {dir}) == 0;
}

/// `work()` (which returns an exit status), its failures said and given their exit status:
/// bad input 2, an out-of-memory stop 3, what cannot be written (`writing`: "the results")
/// and any other error 4.
template <class Work>
int guarded(const AppInfo& info, const std::string& writing, Work&& work) {
    try {
        return work();
    } catch (const CaseError& e) {
        std::cerr << info.name << ": " << e.what() << "\n";
        return kExitBadInput;
    } catch (const OutputRefused& e) {
        std::cerr << info.name << ": " << e.what() << "\n";
        return kExitBadInput;
    } catch (const OutputError& e) {
        std::cerr << info.name << ": cannot write " << writing << ": " << e.what() << "\n";
        return kExitIoError;
    } catch (const std::filesystem::filesystem_error& e) {
        std::cerr << info.name << ": cannot write " << writing << ": " << e.what() << "\n";
        return kExitIoError;
    } catch (const std::bad_alloc&) {
        std::cerr << info.name
                  << ": the run stopped: out of memory (the banner's estimate was exceeded; "
                     "set limits.max_memory or coarsen particles.spacing)\n";
        return kExitBlowUp;
    } catch (const std::exception& e) {
        std::cerr << info.name << ": the run stopped on an error: " << e.what() << "\n";
        return kExitIoError;
    }
}

/// --preview: the scene's data and picture, its counts on stdout.
int preview(const AppInfo& info, const CaseConfig& cfg, const std::string& out_dir) {
    return guarded(info, "the preview", [&] {
        const PreviewResult r = write_preview(cfg, out_dir);
        std::cout << info.name << ": preview of case " << cfg.name << ": " << r.counts << "\n";
        if (draw_preview(r.dir.string()))
            std::cout << "  picture: " << (r.dir / "scene.png").string() << "\n";
        else
            std::cout << "  no picture (" << WCMPS_PYTHON << " with matplotlib and "
                      << WCMPS_TOOLS_DIR
                      << "/preview_scene.py are needed); its data: " << r.dir.string() << "\n";
        return kExitOk;
    });
}
}  // namespace

/// The derived values the banner shows, as TOML comments (they are not keys).
std::string derived_comment(const CaseConfig& c) {
    const ResourceEstimate e = estimate_resources(c);
    std::ostringstream os;
    os.precision(4);
    os << "# Derived from the keys above (not keys; the banner and summary.json show them too):\n"
       << "#   c0 = " << sound_speed(c) << " m/s"
       << (c.sound_speed ? "" : " (derived: 20 sqrt(gH))")
       << ", Tait B = " << c.rho0 * sound_speed(c) * sound_speed(c) / c.gamma << " Pa\n"
       << "#   re = " << effective_radius(c) << " m (" << effective_radius(c) / c.spacing
       << " l0)\n"
       << "#   " << precision_name(c.precision) << " precision (" << c.precision_reason << ")\n"
       << "#   dt <= " << e.dt_upper_s << " s (time.dt_max " << c.dt_max << " s, acoustic "
       << acoustic_dt(c) << " s, body force " << body_force_dt(c) << " s); at least "
       << std::llround(e.steps) << " steps to time.end\n"
       << "#   about " << std::llround(e.fluid) << " fluid and " << std::llround(e.boundary)
       << " wall/dummy particles; memory about " << format_bytes(e.memory_bytes)
       << ", output about " << format_bytes(e.output_bytes) << "\n";
    return os.str();
}

/// OMP_NUM_THREADS unset: as many threads as cores this process may run on (its affinity and
/// cgroup quota), not the library's default (which counts the machine's).
void default_threads() {
    const char* env = std::getenv("OMP_NUM_THREADS");
    if (!env || !*env) omp_set_num_threads(usable_cores());
}

namespace {
/// What the command line asks for.
struct CommandLine {
    std::string case_file, out_dir, restart, list_keys;
    std::vector<std::string> sets;
    bool quiet = false, no_plots = false, print_case = false, preview = false;
};

/// The options of the command line, bound to o's fields; returns the --out option (whose count
/// tells an empty --out from none).
CLI::Option* define_options(CLI::App& cli, CommandLine& o) {
    cli.add_option("--case", o.case_file, "case file (TOML), see cases/README.md");
    cli.add_option("--set", o.sets,
                   "override any case key, KEY=VALUE (repeatable), e.g. --set time.end=0.5")
        ->expected(1)
        ->take_all();
    CLI::Option* out_option =
        cli.add_option("--out", o.out_dir, "output folder (default: out/<case.name>)");
    cli.add_option("--restart", o.restart,
                   "continue from a checkpoint (<out>/checkpoint.h5); without --case the "
                   "checkpoint's own case is used. Only time.end, case.description and the keys "
                   "of [output], [reference] and [oscillation] may differ from the checkpoint's "
                   "case (by --set or --case); any other difference is refused. If the "
                   "checkpoint's case folder is gone, its reference files are not read and "
                   "those probes get no errors (a warning says so)");
    cli.add_flag("--quiet", o.quiet, "no banner and no progress line");
    cli.add_flag("--no-plots", o.no_plots, "do not draw the PNG plots");
    // Plain text for a terminal; the Markdown table is the one in cases/README.md, regenerated
    // with tools/update_key_table.py (a test keeps the two identical).
    cli.add_option("--list-keys", o.list_keys,
                   "print every case key (type, unit, default, range, meaning) and exit; "
                   "--list-keys=markdown prints the table of cases/README.md")
        ->expected(0, 1)
        ->default_str("text")
        ->check(CLI::IsMember({"text", "markdown"}));
    cli.add_flag("--print-case", o.print_case,
                 "print the resolved case (all defaults filled) and exit");
    cli.add_flag("--preview", o.preview,
                 "build the scene without running it: draw its particles by kind, the bodies, "
                 "the sensors with their normals, the gauges and the solids whose loads are "
                 "measured into <out>.preview/scene.png (with particles.csv and scene.json), "
                 "print the counts and exit");
    return out_option;
}

/// The case into cfg: from --case, from the checkpoint of --restart, or the embedded default
/// (each with the --set overrides). kExitOk, or kExitBadInput after saying why.
int read_case(const AppInfo& info, const CommandLine& o, CaseConfig& cfg) {
    try {
        if (!o.restart.empty() && o.case_file.empty()) {
            // The checkpoint carries its resolved case (and the folder of its reference data).
            io::Checkpoint ck;
            try {
                ck = io::read_checkpoint(o.restart);
            } catch (const io::CheckpointError& e) {
                std::cerr << info.name << ": --restart: " << e.what() << "\n";
                return kExitBadInput;
            }
            cfg =
                load_case_text(ck.case_toml, "<checkpoint " + o.restart + ">", ck.case_dir, o.sets);
        } else {
            cfg = o.case_file.empty()
                      ? load_case_text(info.default_text,
                                       std::string("<embedded ") + info.default_name + ">",
                                       info.default_dir, o.sets)
                      : load_case_file(o.case_file, o.sets);
        }
    } catch (const CaseError& e) {
        std::cerr << info.name << ": bad case: " << e.what() << "\n";
        return kExitBadInput;
    }
    return kExitOk;
}

/// run_case into out_dir; a failure to start or to write is said and given its exit code.
int run_and_report(const AppInfo& info, const CaseConfig& cfg, const CommandLine& o,
                   const std::string& out_dir) {
    RunResult r;
    const int failed = guarded(info, "the results", [&] {
        RunOptions opt;
        opt.out_dir = out_dir;
        opt.quiet = o.quiet;
        opt.restart = o.restart;
        r = run_case(cfg, opt);
        return kExitOk;
    });
    if (failed != kExitOk) return failed;
    if (r.exit_code != kExitOk) std::cerr << info.name << ": " << r.message << "\n";
    if (r.exit_code == kExitOk && !o.no_plots) draw_plots(r.out_dir, o.quiet);
    return r.exit_code;
}
}  // namespace

int app_main(const AppInfo& info, int argc, char** argv) {
    io::skip_hdf5_exit_cleanup();
    default_threads();
    CLI::App cli{std::string(info.description) +
                 "\nWith no --case, runs the embedded default case '" + info.default_name + "'."};
    cli.name(info.name);
    CommandLine o;
    const CLI::Option* out_option = define_options(cli, o);
    try {
        cli.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return cli.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << info.name << ": " << e.what() << " (run " << info.name << " --help)\n";
        return kExitBadInput;
    }
    if (!o.list_keys.empty()) {
        std::cout << (o.list_keys == "markdown" ? schema_markdown() : schema_text());
        return kExitOk;
    }

    CaseConfig cfg;
    if (const int code = read_case(info, o, cfg); code != kExitOk) return code;
    for (const std::string& w : cfg.warnings)
        std::cerr << info.name << ": warning: " << w << "\n";
    if (o.print_case) {
        std::cout << cfg.toml_text << "\n" << derived_comment(cfg);
        return kExitOk;
    }
    if (out_option->count() > 0 && o.out_dir.empty()) {
        std::cerr << info.name
                  << ": --out: the output folder's name is empty; nothing was changed\n";
        return kExitBadInput;
    }
    const std::string out_dir = o.out_dir.empty() ? "out/" + cfg.name : o.out_dir;
    if (o.preview) return preview(info, cfg, out_dir);
    return run_and_report(info, cfg, o, out_dir);
}

}  // namespace wcmps::app
