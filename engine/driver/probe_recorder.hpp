// SPDX-License-Identifier: MIT
/// \file
/// \brief probes.csv written as the run goes: one row per output.probe_interval, linearly
/// interpolated between time steps, streamed to disk in bounded memory (the rows are not kept;
/// the analysis at the end reads the file back, so that every error in summary.json can be
/// recomputed from probes.csv as written).
#pragma once

#include "engine/analysis/probes.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace wcmps {

/// The recorder's state between steps, for a checkpoint.
struct RecorderState {
    std::vector<Real> prev;  ///< probe values after the last step
    Real prev_t = 0;         ///< time of the last step [s]
    long next = 0;           ///< index k of the next row, at t = k * interval
};

class ProbeRecorder {
  public:
    /// Creates `path` (throws OutputError naming it and the system error).
    ProbeRecorder(std::filesystem::path path, const ProbeSet& probes, Real interval);
    ~ProbeRecorder();
    ProbeRecorder(const ProbeRecorder&) = delete;
    ProbeRecorder& operator=(const ProbeRecorder&) = delete;

    /// The header and the row at t = 0.
    void start(const ParticleStore& s);
    /// The rows at k * interval <= t, interpolated between the previous step and this one.
    void after_step(const ParticleStore& s, Real t);
    /// Writes out what is buffered; throws OutputError if the file cannot be written.
    void flush();
    /// Closes the file (flushing it); throws OutputError on failure.
    void close();

    RecorderState state() const { return {prev_, prev_t_, next_}; }
    /// Continue a run from its checkpoint's state; the text of its probes.csv so far (header
    /// and rows) is then handed to append().
    void restore(const RecorderState& st);
    void append(const char* text, std::size_t n) { write(text, static_cast<long long>(n)); }
    const std::filesystem::path& path() const { return path_; }
    /// Bytes written so far (after flush(): the size of the file).
    long long bytes() const { return bytes_; }

  private:
    void row(Real t, const std::vector<Real>& v);
    void write(const char* text, long long n);

    std::filesystem::path path_;
    const ProbeSet& probes_;
    Real interval_;
    std::FILE* file_ = nullptr;
    std::vector<Real> prev_;
    Real prev_t_ = 0;
    long next_ = 0;
    long long bytes_ = 0;
};

/// probes.csv read back: each row's t_s and values. Throws OutputError if it cannot be read.
std::vector<std::vector<Real>> read_probe_rows(const std::filesystem::path& path);

}  // namespace wcmps
