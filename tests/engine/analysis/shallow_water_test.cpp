// SPDX-License-Identifier: MIT
#include "engine/analysis/shallow_water.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace wcmps::shallow_water {

TEST(Ritter, KnownValuesAtTheDamAndTheFront) {
    const double g = 9.81, h0 = 0.25;
    const DamBreak d(h0, 0, 4.0, g);
    const double c0 = std::sqrt(g * h0);
    // At the dam: h = 4 h0 / 9 and u = 2 c0 / 3 for every t > 0.
    EXPECT_NEAR(d.at(4.0, 0.7).h, 4 * h0 / 9, 1e-12);
    EXPECT_NEAR(d.at(4.0, 0.7).u, 2 * c0 / 3, 1e-12);
    EXPECT_DOUBLE_EQ(d.front(1.0), 4.0 + 2 * c0);
    EXPECT_EQ(d.at(4.0 + 2.1 * c0, 1.0).h, 0.0);
    EXPECT_EQ(d.at(4.0 - 1.1 * c0, 1.0).h, h0);
    EXPECT_FALSE(d.wet());
}

TEST(Ritter, ConservesTheReservoirVolume) {
    // The water that left [x0 - c0 t, x0] fills (x0, x0 + 2 c0 t]: the integral of h - h0 H(x0-x)
    // vanishes. Midpoint rule on 20000 cells each side of the dam (where h0 H(x0 - x) jumps).
    const double g = 9.81, h0 = 0.35, t = 1.3;
    const DamBreak d(h0, 0, 0.0, g);
    const double c0 = std::sqrt(g * h0);
    double excess = 0;
    const int n = 20000;
    for (const auto& [a, b] : {std::pair{-c0 * t - 0.1, 0.0}, std::pair{0.0, 2 * c0 * t + 0.1}})
        for (int k = 0; k < n; ++k) {
            const double x = a + (b - a) * (k + 0.5) / n;
            excess += (d.at(x, t).h - (x < 0 ? h0 : 0)) * (b - a) / n;
        }
    EXPECT_NEAR(excess, 0.0, 1e-7);
}

TEST(Stoker, SatisfiesTheBoreConditionsAndTheRiemannInvariant) {
    const double g = 9.81, h0 = 0.15, h1 = 0.038;
    const DamBreak d(h0, h1, 0.38, g);
    const double s = d.front_speed(), h2 = d.h2(), u2 = d.u2();
    EXPECT_GT(h2, h1);
    EXPECT_LT(h2, h0);
    EXPECT_NEAR(s * (h2 - h1), h2 * u2, 1e-9);                                     // mass
    EXPECT_NEAR(s * h2 * u2, h2 * u2 * u2 + 0.5 * g * (h2 * h2 - h1 * h1), 1e-9);  // momentum
    EXPECT_NEAR(u2 + 2 * std::sqrt(g * h2), 2 * std::sqrt(g * h0), 1e-9);
    // Janosi et al.: h2 = 0.0832 m, bore at 1.14 m/s (computed independently in Python).
    EXPECT_NEAR(h2, 0.0832, 1e-4);
    EXPECT_NEAR(s, 1.1406, 1e-4);
    EXPECT_NEAR(d.at(0.38 + 0.5 * s - 1e-6, 0.5).h, h2, 1e-12);
    EXPECT_NEAR(d.at(0.38 + 0.5 * s + 1e-6, 0.5).h, h1, 1e-12);
}

TEST(Stoker, ApproachesRitterOnAnAlmostDryBed) {
    const double g = 9.81, h0 = 0.2;
    const DamBreak wet(h0, 1e-7, 0, g);
    EXPECT_NEAR(wet.front_speed() / (2 * std::sqrt(g * h0)), 1.0, 0.05);
    EXPECT_THROW(DamBreak(0.1, 0.2, 0, g), std::invalid_argument);
}

}  // namespace wcmps::shallow_water
