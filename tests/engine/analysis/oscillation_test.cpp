// SPDX-License-Identifier: MIT
// Oscillation statistics on synthetic signals and fields whose answers are known.
#include "engine/analysis/oscillation.hpp"

#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"
#include "tests/support/lattice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace wcmps::oscillation {

namespace {
constexpr double kFs = 5000;
std::vector<double> tones(double seconds, double b, double f1, double a, double f2) {
    std::vector<double> x(static_cast<std::size_t>(seconds * kFs));
    for (std::size_t k = 0; k < x.size(); ++k) {
        const double t = static_cast<double>(k) / kFs;
        x[k] = b * std::sin(2 * std::numbers::pi * f1 * t) +
               a * std::sin(2 * std::numbers::pi * f2 * t);
    }
    return x;
}
}  // namespace

TEST(SignalStats, ASmoothSignalHasNoNoise) {
    const auto p = tones(4, 1000, 1.0, 0, 0);
    const SignalStats s = signal_stats(p, kFs, 10, 0.5, 3.5, 1000);
    EXPECT_LT(s.noise_rms, 1e-4);
    EXPECT_LT(s.hf_fraction, 1e-3);
    EXPECT_NEAR(s.tv_ratio, 1.0, 1e-3);
    EXPECT_EQ(s.samples, 15001);
}

TEST(SignalStats, AToneAboveTheCutoffIsNoiseOfItsRms) {
    // p = B sin(2 pi 2 t) + A sin(2 pi 200 t): sigma_n = A / sqrt(2) / scale. A tone alone
    // above the cut-off has E_hf = 1, below it E_hf = 0 (Welch segments of 0.8 s leave 2 Hz
    // more than six bins from fc: Hann leakage < 1e-3). When
    // A f2 >> B f1 the derivative is that of the fast tone: TV(p) / TV(p~) = A f2 / (B f1); the
    // fast tone is sampled at its extrema (20 samples per period at 250 Hz) to keep it exact.
    const double A = 50, B = 1000, scale = 5886;
    const auto p = tones(4, B, 2.0, A, 200.0);
    const SignalStats s = signal_stats(p, kFs, 10, 0.5, 3.5, scale);
    EXPECT_NEAR(s.noise_rms, A / std::sqrt(2.0) / scale, 1e-3 * A / scale);
    EXPECT_NEAR(signal_stats(tones(4, 0, 1, A, 200.0), kFs, 10, 0.5, 3.5, scale).hf_fraction, 1.0,
                1e-3);
    EXPECT_NEAR(signal_stats(tones(4, B, 2.0, 0, 1), kFs, 10, 0.5, 3.5, scale).hf_fraction, 0.0,
                1e-3);
    const auto q = tones(4, B, 1.0, 0.1 * B, 250.0);
    const SignalStats t = signal_stats(q, kFs, 10, 0.5, 3.5, scale);
    EXPECT_NEAR(t.tv_ratio, 0.1 * 250 / 1.0, 0.01 * 25);
}

TEST(SignalStats, WhiteNoiseRmsIsItsStandardDeviation) {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0, 30.0);
    auto p = tones(4, 1000, 1.0, 0, 0);
    for (double& v : p)
        v += g(rng);
    const SignalStats s = signal_stats(p, kFs, 10, 0.5, 3.5, 1.0);
    // The low-pass keeps the 2 fc / fs share of white noise below fc: sigma sqrt(1 - 2 fc/fs).
    EXPECT_NEAR(s.noise_rms, 30.0 * std::sqrt(1 - 2 * 10 / kFs), 0.6);
    // White noise alone has a flat spectrum: E_hf = 1 - 2 fc / fs.
    std::vector<double> w(p.size());
    for (double& v : w)
        v = g(rng);
    EXPECT_NEAR(signal_stats(w, kFs, 10, 0.5, 3.5, 1.0).hf_fraction, 1 - 2 * 10 / kFs, 0.01);
}

TEST(SignalStats, WindowTooShortGivesNothing) {
    const auto p = tones(1, 1, 1, 0, 0);
    EXPECT_EQ(signal_stats(p, kFs, 10, 0.5, 0.501, 1).samples, 0);
}

TEST(FirstRise, FindsAStep) {
    std::vector<double> p(static_cast<std::size_t>(2 * kFs), 0.0);
    for (std::size_t k = static_cast<std::size_t>(0.8 * kFs); k < p.size(); ++k)
        p[k] = 3000;
    EXPECT_NEAR(first_rise(p, kFs, 20, 5886, 0.1), 0.8, 0.02);
    EXPECT_EQ(first_rise(std::vector<double>(1000, 0.0), kFs, 20, 5886), -1);
}

namespace {
/// A lattice whose particles within `margin` of the edge are marked free surface.
test::Lattice lattice_with_edge(Real margin) {
    test::Lattice lat(40, 40, 0.01, 0.042);
    for (Index i = 0; i < lat.size(); ++i) {
        const Real x = lat.x()[i], y = lat.y()[i];
        const bool edge = x < margin || y < margin || x > 0.39 - margin || y > 0.39 - margin;
        lat.store.data(IntField::Surface)[i] = edge ? 1 : 0;
    }
    return lat;
}
}  // namespace

TEST(SpatialNoise, CheckerboardNoiseOnALattice) {
    // p = P + d (-1)^(a+b): the Shepard average at an interior particle is
    // P + d (-1)^(a+b) (1 + S) / (1 + n0), S = sum_j w_j (-1)^(da+db) over the lattice offsets,
    // so sigma_s = d |1 - (1 + S)/(1 + n0)| / scale exactly.
    const Real l0 = 0.01, re = 0.04, P = 2000, d = 100;
    test::Lattice lat = lattice_with_edge(re);
    for (Index i = 0; i < lat.size(); ++i) {
        const auto a = std::lround(lat.x()[i] / l0), b = std::lround(lat.y()[i] / l0);
        lat.store.data(RealField::P)[i] = P + d * (((a + b) % 2 == 0) ? 1 : -1);
    }
    const kernels::CubicWeight w(re);
    double S = 0, n0 = 0;
    for (int a = -5; a <= 5; ++a)
        for (int b = -5; b <= 5; ++b) {
            const double wij = w.masked((a * a + b * b) * l0 * l0);
            S += wij * (((a + b) % 2 == 0) ? 1 : -1);
            n0 += wij;
        }
    const double expect = d * std::abs(1 - (1 + S) / (1 + n0)) / 5886;
    EXPECT_NEAR(spatial_noise(lat.store, lat.cells.view(), re, 5886), expect, 1e-12);
}

TEST(SpatialNoise, ALinearFieldIsNotNoise) {
    const Real re = 0.04;
    test::Lattice lat = lattice_with_edge(re);
    for (Index i = 0; i < lat.size(); ++i)
        lat.store.data(RealField::P)[i] = 9810 * (0.4 - lat.y()[i]) + 300 * lat.x()[i];
    EXPECT_LT(spatial_noise(lat.store, lat.cells.view(), re, 5886), 1e-12);
}

TEST(Hydrostatic, DepartureOfAScaledHydrostaticField) {
    const Real re = 0.04, H = 0.40, rg = 9810;
    test::Lattice lat = lattice_with_edge(0);
    double s2 = 0;
    long n = 0;
    for (Index i = 0; i < lat.size(); ++i) {
        const Real y = lat.y()[i];
        lat.store.data(RealField::P)[i] = 1.1 * rg * (H - y);
        if (y <= H - re) {
            s2 += (0.1 * rg * (H - y)) * (0.1 * rg * (H - y));
            ++n;
        }
    }
    EXPECT_NEAR(hydrostatic_departure(lat.store, rg, H, re, rg * H),
                std::sqrt(s2 / static_cast<double>(n)) / (rg * H), 1e-12);
    for (Index i = 0; i < lat.size(); ++i)
        lat.store.data(RealField::P)[i] = rg * (H - lat.y()[i]);
    EXPECT_LT(hydrostatic_departure(lat.store, rg, H, re, rg * H), 1e-15);
}

}  // namespace wcmps::oscillation
