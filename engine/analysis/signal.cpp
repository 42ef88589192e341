// SPDX-License-Identifier: MIT
#include "engine/analysis/signal.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace wcmps::signal {

std::vector<Biquad> butterworth_lowpass(int order, double fc, double fs) {
    if (order < 2 || order % 2 != 0) throw std::invalid_argument("Butterworth: even order >= 2");
    if (!(fc > 0) || !(fc < 0.5 * fs)) throw std::invalid_argument("Butterworth: 0 < fc < fs/2");
    const double k = 2 * fs;
    const double wc = k * std::tan(std::numbers::pi * fc / fs);  // pre-warped cut-off [rad/s]
    std::vector<Biquad> sos;
    for (int j = 1; j <= order / 2; ++j) {
        // Analogue pole pair at wc exp(+-i theta), theta = pi (2j + order - 1) / (2 order):
        // s^2 - 2 cos(theta) wc s + wc^2, cos(theta) < 0.
        const double theta = std::numbers::pi * (2.0 * j + order - 1) / (2.0 * order);
        const double a1s = -2 * std::cos(theta) * wc, a2s = wc * wc;
        // Bilinear transform s = k (1 - z^-1) / (1 + z^-1).
        const double c0 = k * k + a1s * k + a2s;
        const double c1 = -2 * k * k + 2 * a2s;
        const double c2 = k * k - a1s * k + a2s;
        sos.push_back({a2s / c0, 2 * a2s / c0, a2s / c0, c1 / c0, c2 / c0});
    }
    return sos;
}

namespace {
/// Transposed direct form II; the state starts at the steady state for a constant input x0
/// (each section has unit DC gain), which removes the start-up transient of a level.
std::vector<double> run(const std::vector<Biquad>& sos, const std::vector<double>& x,
                        bool steady_start) {
    std::vector<double> y = x;
    for (const Biquad& s : sos) {
        const double c = steady_start && !y.empty() ? y.front() : 0.0;
        double z2 = (s.b2 - s.a2) * c;
        double z1 = (s.b1 - s.a1) * c + z2;
        for (double& v : y) {
            const double in = v;
            const double out = s.b0 * in + z1;
            z1 = s.b1 * in - s.a1 * out + z2;
            z2 = s.b2 * in - s.a2 * out;
            v = out;
        }
    }
    return y;
}
}  // namespace

std::vector<double> sosfilt(const std::vector<Biquad>& sos, const std::vector<double>& x) {
    return run(sos, x, false);
}

std::vector<double> filtfilt(const std::vector<Biquad>& sos, const std::vector<double>& x,
                             double fs, double fc) {
    const std::size_t n = x.size();
    if (n < 2) return x;
    const std::size_t pad =
        std::min<std::size_t>(n - 1, static_cast<std::size_t>(std::ceil(6 * fs / fc)));
    std::vector<double> e;
    e.reserve(n + 2 * pad);
    for (std::size_t k = pad; k >= 1; --k)
        e.push_back(2 * x.front() - x[k]);
    e.insert(e.end(), x.begin(), x.end());
    for (std::size_t k = 1; k <= pad; ++k)
        e.push_back(2 * x.back() - x[n - 1 - k]);
    std::vector<double> y = run(sos, e, true);
    std::reverse(y.begin(), y.end());
    y = run(sos, y, true);
    std::reverse(y.begin(), y.end());
    return {y.begin() + static_cast<std::ptrdiff_t>(pad),
            y.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

std::vector<double> lowpass(const std::vector<double>& x, double fs, double fc, int order) {
    return filtfilt(butterworth_lowpass(order, fc, fs), x, fs, fc);
}

std::vector<double> moving_average(const std::vector<double>& x, int window) {
    const auto n = static_cast<std::ptrdiff_t>(x.size());
    const std::ptrdiff_t h = std::max(0, window / 2);
    std::vector<double> prefix(x.size() + 1, 0.0);
    for (std::ptrdiff_t k = 0; k < n; ++k)
        prefix[k + 1] = prefix[k] + x[k];
    std::vector<double> y(x.size());
    for (std::ptrdiff_t k = 0; k < n; ++k) {
        const std::ptrdiff_t a = std::max<std::ptrdiff_t>(0, k - h);
        const std::ptrdiff_t b = std::min<std::ptrdiff_t>(n, k + h + 1);
        y[k] = (prefix[b] - prefix[a]) / static_cast<double>(b - a);
    }
    return y;
}

double total_variation(const std::vector<double>& x) {
    double tv = 0;
    for (std::size_t k = 1; k < x.size(); ++k)
        tv += std::abs(x[k] - x[k - 1]);
    return tv;
}

Spectrum welch(const std::vector<double>& x, double fs, int segment) {
    if (segment < 4 || static_cast<std::size_t>(segment) > x.size())
        throw std::invalid_argument("welch: segment must be in [4, signal length]");
    const auto m = static_cast<std::size_t>(segment);
    std::vector<double> w(m);
    double w2 = 0;
    for (std::size_t k = 0; k < m; ++k) {
        w[k] =
            0.5 *
            (1 - std::cos(2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(m)));
        w2 += w[k] * w[k];
    }
    const std::size_t nf = m / 2 + 1;
    Spectrum s;
    s.f.resize(nf);
    s.psd.assign(nf, 0.0);
    for (std::size_t k = 0; k < nf; ++k)
        s.f[k] = static_cast<double>(k) * fs / static_cast<double>(m);
    Eigen::FFT<double> fft;
    std::vector<double> seg(m);
    std::vector<std::complex<double>> spec;
    int count = 0;
    for (std::size_t start = 0; start + m <= x.size(); start += m / 2) {
        double mean = 0;
        for (std::size_t k = 0; k < m; ++k)
            mean += x[start + k];
        mean /= static_cast<double>(m);
        for (std::size_t k = 0; k < m; ++k)
            seg[k] = (x[start + k] - mean) * w[k];
        fft.fwd(spec, seg);
        for (std::size_t k = 0; k < nf; ++k) {
            double p = std::norm(spec[k]) / (fs * w2);
            if (k != 0 && !(m % 2 == 0 && k == m / 2)) p *= 2;  // one-sided
            s.psd[k] += p;
        }
        ++count;
    }
    for (double& p : s.psd)
        p /= count;
    return s;
}

double high_frequency_fraction(const Spectrum& s, double fc) {
    double hi = 0, all = 0;
    for (std::size_t k = 0; k < s.f.size(); ++k) {
        all += s.psd[k];
        if (s.f[k] > fc) hi += s.psd[k];
    }
    return all > 0 ? hi / all : 0.0;
}

}  // namespace wcmps::signal
