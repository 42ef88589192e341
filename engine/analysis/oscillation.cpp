// SPDX-License-Identifier: MIT
#include "engine/analysis/oscillation.hpp"

#include "engine/analysis/signal.hpp"
#include "kernels/weight.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::oscillation {

SignalStats signal_stats(const std::vector<double>& p, double fs, double fc, double t0, double t1,
                         double scale) {
    SignalStats st;
    st.fc_hz = fc;
    const auto n = static_cast<long>(p.size());
    long a = std::max(0L, static_cast<long>(std::ceil(t0 * fs - 1e-9)));
    long b = std::min(n - 1, static_cast<long>(std::floor(t1 * fs + 1e-9)));
    if (b - a < 16) return st;
    st.t0 = static_cast<double>(a) / fs;
    st.t1 = static_cast<double>(b) / fs;
    st.samples = static_cast<int>(b - a + 1);
    const std::vector<double> lp = signal::lowpass(p, fs, fc);
    std::vector<double> w(p.begin() + a, p.begin() + b + 1), wl(lp.begin() + a, lp.begin() + b + 1);
    double s2 = 0;
    for (std::size_t k = 0; k < w.size(); ++k)
        s2 += (w[k] - wl[k]) * (w[k] - wl[k]);
    st.noise_rms = std::sqrt(s2 / static_cast<double>(w.size())) / scale;
    const double tvl = signal::total_variation(wl);
    st.tv_ratio = tvl > 0 ? signal::total_variation(w) / tvl : 0;
    int seg = 8;
    while (2 * seg <= static_cast<int>(w.size()) / 2)
        seg *= 2;
    st.segment_s = seg / fs;
    st.hf_fraction = signal::high_frequency_fraction(signal::welch(w, fs, seg), fc);
    return st;
}

double first_rise(const std::vector<double>& p, double fs, double fc, double scale,
                  double fraction) {
    if (p.size() < 4) return -1;
    const std::vector<double> lp = signal::lowpass(p, fs, std::min(fc, 0.45 * fs));
    for (std::size_t k = 0; k < lp.size(); ++k)
        if (lp[k] > fraction * scale) return static_cast<double>(k) / fs;
    return -1;
}

void shepard_pressure(const ParticleStore& s, const CellListView& cells, double re,
                      std::vector<double>& out) {
    const kernels::CubicWeight w(re);
    const Index n = s.size();
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* p = s.data(RealField::P);
    const std::int32_t* kind = s.data(IntField::Kind);
    out.assign(static_cast<std::size_t>(n), 0.0);
    double* o = out.data();
#pragma omp parallel for default(none) firstprivate(n, x, y, p, kind, cells, w, o) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        double num = p[i], den = 1;  // the particle itself, w(0) = 1
        for (const IndexRange r : cells.stencil(i))
            for (Index j = r.begin; j < r.end; ++j) {
                const double dx = x[j] - x[i], dy = y[j] - y[i];
                const double wij = kind[j] == kFluid ? w.masked(dx * dx + dy * dy) : 0.0;
                num += wij * p[j];
                den += wij;
            }
        o[i] = num / den;
    }
}

double spatial_noise(const ParticleStore& s, const CellListView& cells, double re, double scale) {
    std::vector<double> bar;
    shepard_pressure(s, cells, re, bar);
    const std::int32_t* kind = s.data(IntField::Kind);
    const std::int32_t* surf = s.data(IntField::Surface);
    const Real* p = s.data(RealField::P);
    double s2 = 0;
    long count = 0;
    for (Index i = 0; i < s.size(); ++i) {
        if (kind[i] != kFluid || surf[i]) continue;
        const double d = p[i] - bar[static_cast<std::size_t>(i)];
        s2 += d * d;
        ++count;
    }
    return count > 0 ? std::sqrt(s2 / static_cast<double>(count)) / scale : 0.0;
}

double hydrostatic_departure(const ParticleStore& s, double rho0_g, double H, double re,
                             double scale) {
    const std::int32_t* kind = s.data(IntField::Kind);
    const std::int32_t* surf = s.data(IntField::Surface);
    const Real* p = s.data(RealField::P);
    const Real* y = s.data(RealField::Y);
    double s2 = 0;
    long count = 0;
    for (Index i = 0; i < s.size(); ++i) {
        if (kind[i] != kFluid || surf[i] || y[i] > H - re) continue;
        const double d = p[i] - rho0_g * (H - y[i]);
        s2 += d * d;
        ++count;
    }
    return count > 0 ? std::sqrt(s2 / static_cast<double>(count)) / scale : 0.0;
}

}  // namespace wcmps::oscillation
