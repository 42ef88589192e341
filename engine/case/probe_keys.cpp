// SPDX-License-Identifier: MIT
// The probes of a resolved case, and their reference and peer files read and checked at load.
#include "engine/case/loader_internal.hpp"
#include "engine/io/series_csv.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

namespace wcmps {

ProbeConfig default_probe() {
    // The schema's defaults of probes.<name>.* (the keys with one: width, wall, method, source,
    // reference, peer_file and the scales), as resolve() would fill them for a kind that uses
    // them.
    using namespace case_detail;
    ProbeConfig p;
    const auto def = [](std::string_view leaf) {
        const KeySpec* k = spec_of({"probes", "*", std::string(leaf)});
        return toml::parse("v = " + std::string(k->def));
    };
    p.width = def("width")["v"].value<double>().value();
    p.wall = value_of(kWallSides, def("wall")["v"].value<std::string>().value()).value();
    p.method = value_of(kDepthMethods, def("method")["v"].value<std::string>().value()).value();
    p.source = value_of(kPressureSources, def("source")["v"].value<std::string>().value()).value();
    p.reference = def("reference")["v"].value<std::string>().value();
    p.peer_file = def("peer_file")["v"].value<std::string>().value();
    p.reference_t_scale = def("reference_t_scale")["v"].value<double>().value();
    p.reference_value_scale = def("reference_value_scale")["v"].value<double>().value();
    return p;
}

namespace case_detail {

namespace {

/// One probe. Which keys a kind requires or refuses was settled by resolve()
/// (probe_key_uses()); a key the kind does not use is absent here, and keeps its
/// default_probe() value.
ProbeConfig read_probe(const toml::table& b, const std::string& name, const Origins& o,
                       const CaseConfig& c) {
    const std::string key = "probes." + name;
    const Real L = c.tank.length, H = c.tank.height;
    ProbeConfig pc = default_probe();
    pc.name = name;
    pc.kind = named_at(b, "kind", kProbeKinds);
    if (const toml::array* ts = b["times"].as_array())
        for (const toml::node& e : *ts)
            pc.times.push_back(e.value<double>().value());
    std::sort(pc.times.begin(), pc.times.end());
    if (auto v = b["x_min"].value<double>()) pc.x_min = *v;
    if (auto v = b["x_max"].value<double>()) pc.x_max = *v;
    if (auto v = b["threshold"].value<double>()) pc.threshold = *v;
    for (const double tk : pc.times)
        if (tk > c.t_end) fail(o, {key + ".times", "time.end"}, "lies beyond time.end");
    if (pc.kind == ProbeKind::VelocityProfile) {
        pc.x = real_at(b, "x");
        if (pc.x < 0 || pc.x > L) fail(o, {key + ".x"}, "lies outside the tank");
    }
    if (auto v = b["reference"].value<std::string>()) pc.reference = *v;
    const std::string kind(name_of(kProbeKinds, pc.kind));
    if (pc.reference == "shallow_water" &&
        !(pc.kind == ProbeKind::Front || pc.kind == ProbeKind::Bore || pc.is_profile()))
        fail(o, {key + ".reference", key + ".kind"},
             "\"shallow_water\" applies to front, bore and profile probes");
    if (!pc.reference.empty() && pc.reference != "shallow_water" && pc.is_profile())
        fail(o, {key + ".reference", key + ".kind"},
             "a " + kind +
                 " is compared with \"shallow_water\" only (a CSV reference would not be read)");
    if (auto v = b["width"].value<double>()) pc.width = *v;
    if (b.contains("wall")) pc.wall = named_at(b, "wall", kWallSides);
    if (b.contains("method")) pc.method = named_at(b, "method", kDepthMethods);
    if (b.contains("source")) pc.source = named_at(b, "source", kPressureSources);
    if (auto v = b["peer_file"].value<std::string>()) pc.peer_file = *v;
    if (auto v = b["reference_t_scale"].value<double>()) pc.reference_t_scale = *v;
    if (auto v = b["reference_value_scale"].value<double>()) pc.reference_value_scale = *v;
    if (pc.kind == ProbeKind::Depth) {
        pc.x = real_at(b, "x");
        if (pc.x < 0 || pc.x > L) fail(o, {key + ".x"}, "lies outside the tank");
    }
    if (pc.kind == ProbeKind::WallPressure) {
        pc.diameter = real_at(b, "diameter");
        if (b.contains("solid")) {
            // On a body: placed once the solids are drawn (check_sensors).
            pc.solid = str_at(b, "solid");
            if (b.contains("y"))
                fail(o, {key + ".y", key + ".solid"},
                     "has no effect on a sensor on a body (its place is at): remove it");
            if (!b.contains("at"))
                fail(o, {key + ".at", key + ".solid"}, "is required for a sensor on a body");
            const toml::array& a = *b["at"].as_array();
            pc.at = {a[0].value<double>().value(), a[1].value<double>().value()};
        } else {
            if (b.contains("at"))
                fail(o, {key + ".at", key + ".solid"},
                     "places a sensor on a body, and solid names none: add solid or remove it");
            if (!b.contains("y"))
                fail(o, {key + ".y", key + ".kind"},
                     "is required for a wall_pressure probe on the tank's wall (or give solid "
                     "and at)");
            pc.y = real_at(b, "y");
            if (pc.y < 0 || pc.y > H) fail(o, {key + ".y"}, "lies outside the wall");
            if (pc.wall == WallSide::Right && c.tank.right == EndKind::Outflow)
                fail(o, {key + ".wall", "tank.right"}, "the right end is an outflow, not a wall");
        }
    }
    return pc;
}

}  // namespace

void build_probes(const toml::table& t, const Origins& o, CaseConfig& c) {
    if (const toml::table* p = t["probes"].as_table())
        for (const auto& [k, node] : *p)
            c.probes.push_back(read_probe(*node.as_table(), std::string(k.str()), o, c));
}
/// The reference files of the probes (issue 22), read at load with the reader of the errors
/// (validation::read_reference: a header line, then time, value rows, at least two, time
/// increasing strictly), so that a missing or malformed file is refused before the run, naming
/// the file and its line, instead of becoming an "error" entry of summary.json after it. The
/// peers' files of a probe (peers/*/<peer_file>, which tools/plot_run.py plots with
/// np.loadtxt, t in s and the value in SI units) pass the same checks, and at least one must
/// exist. When the case folder itself is gone (the folder a checkpoint or the embedded case
/// names, moved or deleted since) nothing can be checked, and the run must still be able to
/// continue: the loader then warns and drops those references, so that the probes get no
/// errors and no reference in the plots.
void check_references(CaseConfig& c, const Origins& o) {
    namespace fs = std::filesystem;
    // Only a regular file of sensible size is read: a device or a FIFO named by mistake (or by
    // the fuzzer, tests/fuzz) would block the load or fill the memory. A measured series of
    // 10^6 rows is 30 MB.
    constexpr std::uintmax_t kMaxBytes = 64u << 20;
    const auto readable = [&o](const fs::path& f, const std::string& key) {
        std::error_code e;
        if (!fs::exists(f, e)) return;  // read_reference says "cannot open"
        if (!fs::is_regular_file(f, e)) fail(o, {key}, f.string() + ": not a regular file");
        if (fs::file_size(f, e) > kMaxBytes)
            fail(o, {key}, f.string() + ": larger than 64 MiB, not a reference series");
    };
    const fs::path dir = c.case_dir.empty() ? fs::path(".") : fs::path(c.case_dir);
    std::error_code ec;
    const bool folder = fs::is_directory(dir, ec);
    std::string dropped;
    for (ProbeConfig& p : c.probes) {
        const std::string key = "probes." + p.name;
        const bool csv = !p.reference.empty() && p.reference != "shallow_water";
        if (!folder) {
            if (csv) dropped += (dropped.empty() ? "" : ", ") + key + ".reference";
            if (!p.peer_file.empty()) dropped += (dropped.empty() ? "" : ", ") + key + ".peer_file";
            if (csv) p.reference.clear();
            p.peer_file.clear();
            continue;
        }
        if (csv) {
            readable(dir / p.reference, key + ".reference");
            try {
                validation::read_reference((dir / p.reference).string(), p.reference_t_scale,
                                           p.reference_value_scale, c.reference_time_origin);
            } catch (const std::runtime_error& e) {
                fail(o, {key + ".reference"}, e.what());
            }
        }
        if (!p.peer_file.empty()) {
            const fs::path peers = dir / "peers";
            std::vector<fs::path> files;  // as plot_run.py's glob peers/*/<peer_file>
            try {
                if (fs::is_directory(peers, ec))
                    for (const auto& e : fs::directory_iterator(peers, ec))
                        if (e.is_directory(ec) && !e.path().filename().string().starts_with(".") &&
                            fs::exists(e.path() / p.peer_file, ec))
                            files.push_back(e.path() / p.peer_file);
            } catch (const fs::filesystem_error& e) {
                fail(o, {key + ".peer_file"}, e.what());
            }
            std::sort(files.begin(), files.end());
            if (files.empty())
                fail(o, {key + ".peer_file"},
                     "no folder of " + peers.string() + " holds a file " + p.peer_file);
            for (const fs::path& f : files) {
                readable(f, key + ".peer_file");
                try {
                    validation::read_reference(f.string(), 1, 1, 0);
                } catch (const std::runtime_error& e) {
                    fail(o, {key + ".peer_file"}, e.what());
                }
            }
        }
    }
    if (!dropped.empty())
        c.warnings.push_back(o.source + ": the case folder " + dir.string() +
                             " no longer exists: " + dropped +
                             " not read (those probes get no errors in summary.json and no "
                             "reference in the plots; the run itself is not affected)");
}

}  // namespace case_detail
}  // namespace wcmps
