// SPDX-License-Identifier: MIT
#include "engine/driver/probe_recorder.hpp"

#include "engine/driver/output_folder.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

namespace wcmps {

namespace {
[[noreturn]] void io_failure(const std::string& what, const std::filesystem::path& path) {
    throw_output_error(what + " " + path.string(), std::error_code(errno, std::generic_category()));
}
}  // namespace

ProbeRecorder::ProbeRecorder(std::filesystem::path path, const ProbeSet& probes, Real interval)
    : path_(std::move(path)), probes_(probes), interval_(interval) {
    file_ = std::fopen(path_.c_str(), "w");
    if (!file_) io_failure("cannot create", path_);
}

ProbeRecorder::~ProbeRecorder() {
    if (file_) std::fclose(file_);
}

void ProbeRecorder::write(const char* text, long long n) {
    if (n < 0 ||
        std::fwrite(text, 1, static_cast<std::size_t>(n), file_) != static_cast<std::size_t>(n))
        io_failure("cannot write", path_);
    bytes_ += n;
}

void ProbeRecorder::start(const ParticleStore& s) {
    std::string header;
    const auto cols = probes_.columns();
    for (std::size_t k = 0; k < cols.size(); ++k)
        header += (k ? "," : "") + cols[k];
    header += "\n";
    write(header.c_str(), static_cast<long long>(header.size()));
    prev_t_ = 0;
    prev_ = probes_.evaluate(s);
    row(0, prev_);
    next_ = 1;
}

void ProbeRecorder::after_step(const ParticleStore& s, Real t) {
    const std::vector<Real> cur = probes_.evaluate(s);
    std::vector<Real> v(cur.size());
    // The sampling times are k * interval (not a running sum), so a restarted run and an
    // uninterrupted one sample the same instants.
    while (static_cast<Real>(next_) * interval_ <= t * (1 + 1e-12)) {
        const Real ts = static_cast<Real>(next_) * interval_;
        const Real a = t > prev_t_ ? (ts - prev_t_) / (t - prev_t_) : Real(1);
        for (std::size_t k = 0; k < cur.size(); ++k)
            v[k] = prev_[k] + a * (cur[k] - prev_[k]);
        row(ts, v);
        ++next_;
    }
    prev_ = cur;
    prev_t_ = t;
}

void ProbeRecorder::row(Real t, const std::vector<Real>& v) {
    char buf[48];
    write(buf, std::snprintf(buf, sizeof buf, "%.7f", t));
    for (const Real x : v)
        write(buf, std::snprintf(buf, sizeof buf, ",%.7g", x));
    write("\n", 1);
}

void ProbeRecorder::flush() {
    if (file_ && std::fflush(file_) != 0) io_failure("cannot write", path_);
}

void ProbeRecorder::close() {
    if (!file_) return;
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) io_failure("cannot write", path_);
}

void ProbeRecorder::restore(const RecorderState& st) {
    if (st.prev.size() + 1 != probes_.columns().size())
        throw std::runtime_error(
            "the checkpoint's probe rows have " + std::to_string(st.prev.size()) +
            " values, this case's probes.csv has " + std::to_string(probes_.columns().size() - 1) +
            " columns after t_s (a checkpoint of another case or of an older engine)");
    prev_ = st.prev;
    prev_t_ = st.prev_t;
    next_ = st.next;
}

std::vector<std::vector<Real>> read_probe_rows(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) io_failure("cannot read", path);
    std::vector<std::vector<Real>> rows;
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        std::vector<Real> r;
        const char* p = line.c_str();
        while (*p) {
            char* end = nullptr;
            const Real v = std::strtod(p, &end);
            if (end == p) break;  // not a number: a row cut by a kill
            r.push_back(v);
            p = *end == ',' ? end + 1 : end;
        }
        rows.push_back(std::move(r));
    }
    if (in.bad()) io_failure("cannot read", path);
    return rows;
}

}  // namespace wcmps
