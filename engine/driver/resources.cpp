// SPDX-License-Identifier: MIT
#include "engine/driver/resources.hpp"

#include "engine/case/loader.hpp"
#include "engine/core/fields.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/solids.hpp"
#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sched.h>
#include <sstream>
#include <sys/resource.h>
#include <sys/statvfs.h>

namespace fs = std::filesystem;

namespace wcmps {

namespace {

// Bytes per particle of one ParticleStore: every field is allocated (fields.hpp).
constexpr double kStoreBytes = kNumRealFields * sizeof(Real) + kNumIntFields * sizeof(std::int32_t);
// Bytes per particle of a snapshot: every non-scratch field plus the points (x, y, 0) for
// ParaView; and of a checkpoint: every non-scratch field.
double field_bytes(bool with_points) {
    double b = with_points ? 3 * sizeof(double) : 0;
    for (const FieldInfo& f : kRealFieldInfo)
        if (f.role != FieldRole::Scratch) b += sizeof(double);
    for (const FieldInfo& f : kIntFieldInfo)
        if (f.role != FieldRole::Scratch) b += sizeof(std::int32_t);
    return b;
}
// Stores alive at the peak: the particles, the last good state (Simulation::backup_), the copy a
// checkpoint writes and, for steps longer than a quarter of a second, the start of the step
// (Simulation::set_interruptible). The sort's buffers, the cell list, the kernels' per-thread
// caches and the snapshot writer's points add about 400 B per particle. Measured peak resident
// sizes (Zhou case, WC-MPS, 1 thread): 75.6 MB at 31,700 particles, 233 MB at 123,000 and
// 1,022 MB at 476,000 (whose steps are interruptible), against 100, 296 and 1,052 MB estimated
// (test DambreakDry.MemoryEstimateBoundsTheMeasuredPeak).
constexpr double kStoresAtPeak = 4;
constexpr double kListBytes = 400;
// Implicit MPS: the sparse Poisson matrix (about 30 neighbours within 3.1 l0, a double and an
// index each), its preconditioner and the Krylov vectors: measured 1,150 B per particle more
// than WC-MPS at 123,000 particles (375.5 against 233 MB).
constexpr double kPpeBytes = 1200;
// The process without particles: code, libraries (HDF5, OpenMP), stacks.
constexpr double kBaseBytes = 32e6;
// An HDF5 snapshot's own overhead (attributes, dataset headers) and the XDMF entry.
constexpr double kSnapshotOverhead = 24e3;
// A probes.csv row: "%.7f" time and ",%.7g" per value (at most 15 characters each).
constexpr double kCsvValueBytes = 15;

Index lattice_count(Real extent, Real l0) {
    return static_cast<Index>(std::llround(std::max<Real>(0, extent) / l0));
}

std::string key_value(const char* key, double v, const char* unit) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s = %g%s%s", key, v, *unit ? " " : "", unit);
    return buf;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, v >= 1e6 ? "%.2g" : "%.0f", v);
    return buf;
}

/// A number from a /proc or /sys file ("max" or a missing file: infinity).
double read_number(const fs::path& p) {
    std::ifstream in(p);
    std::string s;
    if (!(in >> s) || s == "max") return std::numeric_limits<double>::infinity();
    try {
        return std::stod(s);
    } catch (const std::exception&) {
        return std::numeric_limits<double>::infinity();
    }
}

/// The process's cgroup (v2) folder under /sys/fs/cgroup, or "".
fs::path cgroup_dir() {
    std::ifstream in("/proc/self/cgroup");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("0::", 0) == 0) return fs::path("/sys/fs/cgroup") / line.substr(4);
    return {};
}

/// An upper bound of the wall and dummy particles of the solids of [solids] (method.md §7.2):
/// the band of a body is at most layers l0 deep in the maximum norm, sqrt 2 layers l0 across a
/// slanted face, so at most sqrt 2 layers perimeter / l0 nodes plus a block of layers^2 at each
/// vertex, and never more than the nodes the solid covers.
double solid_particles(const CaseConfig& c, const SceneInfo& s) {
    const scene::SceneFrame f = scene::scene_frame(c, s.length, s.wall_layers);
    const double l0 = c.spacing, layers = s.wall_layers;
    double n = 0;
    for (std::size_t k = 0; k < c.solids.size(); ++k) {
        if (scene::is_part(c.solids, k)) continue;
        const scene::Region r = scene::solid_region(c.solids, k, f);
        double perimeter = 0, vertices = 0;
        for (const scene::Segment& seg : scene::boundary_segments(r)) {
            perimeter += std::hypot(seg.b.x() - seg.a.x(), seg.b.y() - seg.a.y());
            vertices += 1;
        }
        n += std::min(std::sqrt(2.0) * layers * perimeter / l0 + vertices * layers * layers,
                      scene::area(r) / (l0 * l0) + perimeter / l0 + 4);
    }
    return n;
}

}  // namespace

ResourceEstimate estimate_resources(const CaseConfig& c) {
    ResourceEstimate e;
    const Real l0 = c.spacing;
    const SceneInfo s = scene_extent(c, effective_radius(c));
    for (const WaterBlock& b : c.water)
        e.fluid += static_cast<double>(lattice_count(std::min(b.x_max, s.length) - b.x_min, l0)) *
                   static_cast<double>(lattice_count(b.y_max - b.y_min, l0));
    // Walls: the floor under the channel and both corners, the side walls, the gate.
    const double layers = s.wall_layers;
    const double nx = std::ceil(s.length / l0) + 2 * layers;
    const double ny = std::ceil(c.tank.height / l0);
    const double sides = c.tank.right == EndKind::Wall ? 2 : 1;
    e.boundary = nx * layers + sides * ny * layers +
                 (c.gate.enabled ? std::ceil(c.gate.height / l0) * layers : 0) +
                 solid_particles(c, s);
    e.particles = e.fluid + e.boundary;

    e.dt_upper_s = dt_upper_bound(c);
    e.steps = std::ceil(c.t_end / e.dt_upper_s);
    e.probe_rows = std::floor(c.t_end / c.probe_interval) + 1;
    e.snapshots = c.snapshots ? std::floor(c.t_end / c.snapshot_interval) + 2 : 0;

    // Probe columns: t_s, one per series probe, the two energies.
    double series = 0;
    for (const ProbeConfig& p : c.probes)
        series += p.is_profile() ? 0 : 1;
    const double cols = series + 3;
    e.probes_bytes = e.probe_rows * (cols * kCsvValueBytes + 1);
    e.snapshot_bytes = e.particles * field_bytes(true) + kSnapshotOverhead;
    double profiles = 0;  // profiles/*.csv: a row of about 40 characters per bin and time
    for (const ProbeConfig& p : c.probes)
        if (p.is_profile())
            profiles += static_cast<double>(p.times.size()) * 40 *
                        (p.kind == ProbeKind::SurfaceProfile ? s.length / l0 : c.tank.height / l0);
    const double checkpoint = e.particles * field_bytes(false) + e.probes_bytes;
    // A failed run adds the last good and the failed state; plots about 1 MB.
    e.output_bytes = e.snapshots * e.snapshot_bytes + e.probes_bytes + profiles + checkpoint +
                     2 * e.snapshot_bytes + 1e6;

    // The end of the run reads probes.csv back for the errors and the oscillation statistics:
    // the rows, and a copy per signal being filtered.
    e.analysis_bytes = e.probe_rows * cols * sizeof(double) * 3;
    const double per_particle =
        kStoresAtPeak * kStoreBytes + kListBytes + (c.method == Method::Mps ? kPpeBytes : 0);
    e.memory_bytes = kBaseBytes + e.particles * per_particle + e.analysis_bytes;
    return e;
}

ResourceLimits resource_limits(const CaseConfig& c, const fs::path& out_dir) {
    ResourceLimits l;
    l.memory_bytes = std::numeric_limits<double>::infinity();
    auto take = [&](double v, const std::string& from) {
        if (v < l.memory_bytes) {
            l.memory_bytes = v;
            l.memory_from = from;
        }
    };
    {
        std::ifstream in("/proc/meminfo");
        std::string key, unit;
        double kb = 0;
        while (in >> key >> kb >> unit)
            if (key == "MemAvailable:") take(kb * 1024, "MemAvailable in /proc/meminfo");
    }
    if (const fs::path cg = cgroup_dir(); !cg.empty()) {
        const double max = read_number(cg / "memory.max");
        const double cur = read_number(cg / "memory.current");
        if (std::isfinite(max))
            take(max - (std::isfinite(cur) ? cur : 0), "the cgroup's memory.max");
    }
    for (const auto& [res, name] :
         {std::pair{RLIMIT_AS, "ulimit -v"}, {RLIMIT_DATA, "ulimit -d"}}) {
        rlimit r{};
        if (getrlimit(res, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
            take(static_cast<double>(r.rlim_cur), name);
    }
    if (c.max_memory) take(*c.max_memory, "limits.max_memory");

    fs::path at = fs::absolute(out_dir).lexically_normal();
    std::error_code ec;
    while (!at.empty() && !fs::exists(at, ec) && at != at.parent_path())
        at = at.parent_path();
    l.disk_at = at;
    struct statvfs v {};
    if (statvfs(at.c_str(), &v) == 0)
        l.disk_bytes = static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
    return l;
}

void check_resources(const CaseConfig& c, const ResourceEstimate& e, const ResourceLimits& l) {
    const std::string src = c.source_path;
    if (e.steps > kMaxSteps) {
        const bool by_dt_max = c.dt_max <= e.dt_upper_s;
        std::ostringstream os;
        os << src << ": key '" << (by_dt_max ? "time.dt_max" : "time.end")
           << "': " << key_value("time.end", c.t_end, "s") << " with a time step of at most "
           << e.dt_upper_s << " s ("
           << (by_dt_max ? "time.dt_max" : "the acoustic, body-force and viscous limits")
           << ") needs at least " << num(e.steps) << " steps; a run may take at most "
           << num(kMaxSteps) << ": " << (by_dt_max ? "raise time.dt_max" : "shorten time.end");
        throw CaseError(os.str());
    }
    if (e.particles > static_cast<double>(std::numeric_limits<Index>::max()) / 2)
        throw CaseError(
            src + ": key 'particles.spacing': " + key_value("particles.spacing", c.spacing, "m") +
            " gives " + num(e.particles) +
            " particles, more than the engine's 32-bit particle index allows "
            "(about 1e9): coarsen particles.spacing or make the water smaller");
    if (e.memory_bytes > l.memory_bytes) {
        const bool by_probes = e.analysis_bytes > 0.5 * e.memory_bytes;
        std::ostringstream os;
        os << src << ": key '" << (by_probes ? "output.probe_interval" : "particles.spacing")
           << "': "
           << (by_probes ? key_value("output.probe_interval", c.probe_interval, "s") + " gives " +
                               num(e.probe_rows) + " probe rows"
                         : key_value("particles.spacing", c.spacing, "m") + " gives " +
                               num(e.particles) + " particles")
           << ", about " << format_bytes(e.memory_bytes) << " of memory, but this process may use "
           << format_bytes(l.memory_bytes) << " (" << l.memory_from
           << "): " << (by_probes ? "raise output.probe_interval" : "coarsen particles.spacing")
           << " (limits.max_memory sets the limit)";
        throw CaseError(os.str());
    }
    if (l.disk_bytes >= 0 && e.output_bytes > l.disk_bytes) {
        const double snaps = e.snapshots * e.snapshot_bytes;
        std::string key, what, cure;
        if (snaps >= e.probes_bytes) {
            key = "output.snapshot_interval";
            what = key_value("output.snapshot_interval", c.snapshot_interval, "s") + " gives " +
                   num(e.snapshots) + " snapshots of " + format_bytes(e.snapshot_bytes);
            cure = "raise output.snapshot_interval or set output.snapshots = false";
        } else {
            key = "output.probe_interval";
            what = key_value("output.probe_interval", c.probe_interval, "s") + " gives " +
                   num(e.probe_rows) + " rows of probes.csv";
            cure = "raise output.probe_interval";
        }
        throw CaseError(src + ": key '" + key + "': " + what + ", an output of about " +
                        format_bytes(e.output_bytes) + ", but the file system of " +
                        l.disk_at.string() + " has " + format_bytes(l.disk_bytes) +
                        " free: " + cure);
    }
}

int usable_cores() {
    int n = 0;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
    if (n <= 0) n = 1;
    // A cgroup v2 CPU quota ("quota period" in cpu.max) caps the cores actually given.
    if (const fs::path cg = cgroup_dir(); !cg.empty()) {
        std::ifstream in(cg / "cpu.max");
        std::string quota;
        double period = 0;
        if (in >> quota >> period && quota != "max" && period > 0) {
            try {
                const int q = static_cast<int>(std::ceil(std::stod(quota) / period));
                if (q > 0) n = std::min(n, q);
            } catch (const std::exception&) {
            }
        }
    }
    return n;
}

std::string format_bytes(double b) {
    char buf[32];
    if (!std::isfinite(b)) return "unlimited";
    if (b < 1e3)
        std::snprintf(buf, sizeof buf, "%.0f B", b);
    else if (b < 1e6)
        std::snprintf(buf, sizeof buf, "%.1f kB", b / 1e3);
    else if (b < 1e9)
        std::snprintf(buf, sizeof buf, "%.1f MB", b / 1e6);
    else if (b < 1e12)
        std::snprintf(buf, sizeof buf, "%.1f GB", b / 1e9);
    else if (b < 1e15)
        std::snprintf(buf, sizeof buf, "%.1f TB", b / 1e12);
    else
        std::snprintf(buf, sizeof buf, "%.1f PB", b / 1e15);
    return buf;
}

}  // namespace wcmps
