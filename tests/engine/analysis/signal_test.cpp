// SPDX-License-Identifier: MIT
// Signal processing on synthetic signals with known answers.
#include "engine/analysis/signal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

namespace wcmps::signal {

namespace {
std::vector<double> sine(double f, double fs, double seconds, double amp = 1, double phase = 0) {
    std::vector<double> x(static_cast<std::size_t>(seconds * fs));
    for (std::size_t k = 0; k < x.size(); ++k)
        x[k] = amp * std::sin(2 * std::numbers::pi * f * static_cast<double>(k) / fs + phase);
    return x;
}
double rms(const std::vector<double>& x, std::size_t from, std::size_t to) {
    double s = 0;
    for (std::size_t k = from; k < to; ++k)
        s += x[k] * x[k];
    return std::sqrt(s / static_cast<double>(to - from));
}
}  // namespace

TEST(Butterworth, MagnitudeResponseIsMaximallyFlatWithMinus3dBAtCutoff) {
    // |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2N)) for the bilinear Butterworth.
    const double fs = 1000, fc = 50;
    const auto sos = butterworth_lowpass(4, fc, fs);
    ASSERT_EQ(sos.size(), 2u);
    for (const double f : {0.0, 10.0, 50.0, 120.0, 300.0}) {
        std::complex<double> h = 1;
        const std::complex<double> z1 = std::polar(1.0, -2 * std::numbers::pi * f / fs);
        for (const Biquad& s : sos)
            h *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
        const double r = std::tan(std::numbers::pi * f / fs) / std::tan(std::numbers::pi * fc / fs);
        EXPECT_NEAR(std::norm(h), 1 / (1 + std::pow(r, 8)), 1e-12) << f;
    }
}

TEST(Filtfilt, PassesASlowSineWithoutLagAndRemovesAFastOne) {
    const double fs = 5000, fc = 10;
    auto slow = sine(1.0, fs, 4.0);
    const auto fast = sine(400.0, fs, 4.0, 0.5);
    std::vector<double> x(slow.size());
    for (std::size_t k = 0; k < x.size(); ++k)
        x[k] = slow[k] + fast[k];
    const auto y = lowpass(x, fs, fc);
    // Interior: gain |H(1 Hz)|^2 = 1 to 1e-8 and no phase shift, 400 Hz gone (gain 1e-25).
    double err = 0;
    for (std::size_t k = 2500; k < x.size() - 2500; ++k)
        err = std::max(err, std::abs(y[k] - slow[k]));
    EXPECT_LT(err, 1e-3);
}

TEST(Filtfilt, ConstantAndLinearSignalsAreKeptExactlyAtTheEnds) {
    // Odd extension and steady-state start: a ramp passes unchanged, ends included.
    std::vector<double> x(2000);
    for (std::size_t k = 0; k < x.size(); ++k)
        x[k] = 3.0 + 0.01 * static_cast<double>(k);
    const auto y = lowpass(x, 1000, 20);
    for (std::size_t k = 0; k < x.size(); ++k)
        EXPECT_NEAR(y[k], x[k], 1e-6) << k;
}

TEST(MovingAverage, AveragesTheCentredWindow) {
    const std::vector<double> x{1, 2, 3, 4, 5, 6};
    const auto y = moving_average(x, 3);
    EXPECT_DOUBLE_EQ(y[0], 1.5);  // shrinks at the ends
    EXPECT_DOUBLE_EQ(y[2], 3.0);
    EXPECT_DOUBLE_EQ(y[5], 5.5);
}

TEST(TotalVariation, OfASineIsFourAmplitudesPerPeriod) {
    // 5 periods sampled at the extrema (every 500 samples): 4 A per period, less the last
    // sample's distance from 0 (the series stops one sample before t = 1 s).
    const auto x = sine(5.0, 10000, 1.0, 2.0);
    EXPECT_NEAR(total_variation(x), 5 * 4 * 2.0 - std::abs(x.back()), 1e-9);
}

TEST(Welch, WhiteNoiseHasAFlatDensityWithTheRightVariance) {
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0, 2.0);
    std::vector<double> x(1 << 16);
    for (double& v : x)
        v = g(rng);
    const double fs = 1000;
    const auto s = welch(x, fs, 1024);
    // Parseval: the integral of the one-sided density is the variance (4).
    double integral = 0;
    for (std::size_t k = 0; k < s.f.size(); ++k)
        integral += s.psd[k] * fs / 1024;
    EXPECT_NEAR(integral, 4.0, 0.1);
    // Flat: the energy above fs/4 is half.
    EXPECT_NEAR(high_frequency_fraction(s, fs / 4), 0.5, 0.02);
}

TEST(Welch, ASineHasItsEnergyAtItsFrequency) {
    const double fs = 2000;
    auto x = sine(100.0, fs, 8.0, 1.0);
    const auto s = welch(x, fs, 2000);
    std::size_t peak = 0;
    for (std::size_t k = 0; k < s.psd.size(); ++k)
        if (s.psd[k] > s.psd[peak]) peak = k;
    EXPECT_DOUBLE_EQ(s.f[peak], 100.0);
    EXPECT_NEAR(high_frequency_fraction(s, 50.0), 1.0, 1e-6);
    EXPECT_NEAR(high_frequency_fraction(s, 150.0), 0.0, 1e-4);
    EXPECT_NEAR(rms(x, 0, x.size()), std::sqrt(0.5), 1e-6);
}

TEST(Butterworth, RejectsImpossibleDesigns) {
    EXPECT_THROW(butterworth_lowpass(3, 10, 100), std::invalid_argument);
    EXPECT_THROW(butterworth_lowpass(4, 60, 100), std::invalid_argument);
    EXPECT_THROW(welch({1, 2, 3}, 10, 8), std::invalid_argument);
}

}  // namespace wcmps::signal
