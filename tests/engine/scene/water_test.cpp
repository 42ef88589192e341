// SPDX-License-Identifier: MIT
// Where water starts (engine/scene/water.*, method.md §7.3): compressed from each column's own
// bottom for its depth below the surface, so that still water of any shape, over a slope, a step
// and around a submerged box, starts hydrostatic and stays still.
#include "engine/scene/water.hpp"

#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"
#include "engine/simulation.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace wcmps {

namespace {
// A 1 m x 0.6 m tank with a step at the left wall, a 1:2 slope up to the right wall and a box
// held under water, filled to 0.4 m from a seed: l0 = 0.01 m, c0 = 20 m/s.
const std::string kStillScene = R"(
[case]
name = "still_scene"
[tank]
length = 1.0
height = 0.6
[water.pool]
shape = "fill"
seed = [0.5, 0.3]
level = 0.4
[solids.step]
shape = "box"
x_min = 0.0
x_max = 0.2
y_min = 0.0
y_max = 0.1
[solids.slope]
shape = "polyline"
points = [[0.6, 0.0], [1.0, 0.2]]
[solids.block]
shape = "box"
x_min = 0.35
x_max = 0.45
y_min = 0.15
y_max = 0.22
[particles]
spacing = 0.01
[eos]
sound_speed = 20.0
[time]
end = 3.0
[output]
snapshots = false
)";
constexpr Real kLevel = 0.4, kC0 = 20.0, kG = 9.81, kRhoG = 1000 * 9.81, kL0 = 0.01;

}  // namespace

TEST(Water, AColumnOverASolidIsCompressedFromTheSolidsFace) {
    // The first water row above the submerged box (top 0.22 m) starts l0/2 above it and sits
    // where the hydrostatic compression of that column from the box's face puts it: the spacing
    // at depth d is l0 (1 + a d)^(-1/(kappa gamma)), a = rho0 g / B.
    const CaseConfig c = load_case_text(kStillScene, "s.toml", ".", {});
    ParticleStore s;
    const Real B = 1000 * kC0 * kC0 / c.gamma;
    const Real kappa =
        kernels::lattice_compression_exponent(kernels::CubicWeight(c.mps.re * kL0), kL0);
    build_scene(c, c.mps.re * kL0, B, kappa, s);
    const Real a = 1000 * kG / B;
    const Real expected =
        0.22 + hydrostatic_row_height(0.5 * kL0, kLevel - 0.22, a, kappa * c.gamma);
    int found = 0;
    for (Index i = 0; i < s.size(); ++i) {
        const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
        if (s.data(IntField::Kind)[i] != kFluid || std::abs(x - 0.405) > 1e-9) continue;
        if (y > 0.22 && y < 0.23) {
            EXPECT_NEAR(y, expected, 1e-12);
            ++found;
        }
    }
    EXPECT_EQ(found, 1);
    EXPECT_LT(expected, 0.22 + 0.5 * kL0);  // compressed towards the face
}

namespace {
struct Stillness {
    Real rms_u = 0;  ///< RMS speed of the fluid over the last second [m/s]
    Real worst = 0;  ///< largest speed of a fluid particle over the last second [m/s]
    Real rms_p = 0;  ///< RMS departure of the interior's time-averaged pressure, of rho0 g H
    int inside = 0;  ///< fluid particles found inside a solid (every 25 steps)
    Index fluid0 = 0, fluid1 = 0;
    int interior = 0;  ///< particles 3 l0 and more below the level
};

Stillness still_run(const std::string& text) {
    Simulation sim(load_case_text(text, "s.toml", ".", {}));
    const scene::SceneFrame f =
        scene::scene_frame(sim.config(), 1.0, sim.derived().scene.wall_layers);
    const scene::Region solid = scene::fixed_union(scene::scene_bodies(sim.config(), f));
    Stillness r;
    r.fluid0 = sim.count(Kind::Fluid);
    Real sum_u2 = 0;
    long samples = 0;
    std::map<std::int32_t, std::array<Real, 3>> mean;  // id -> sums of y, p, samples
    while (sim.time() < 3.0 - 1e-9) {
        sim.step();
        if (sim.steps() % 25 != 0) continue;
        const ParticleStore& s = sim.particles();
        for (Index i = 0; i < s.size(); ++i) {
            if (s.data(IntField::Kind)[i] != kFluid) continue;
            const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
            r.inside += scene::bg::within(scene::Point(x, y), solid);
            if (sim.time() < 2.0) continue;
            const Real u2 = s.data(RealField::U)[i] * s.data(RealField::U)[i] +
                            s.data(RealField::V)[i] * s.data(RealField::V)[i];
            sum_u2 += u2;
            ++samples;
            r.worst = std::max(r.worst, std::sqrt(u2));
            auto& m = mean[s.data(IntField::Id)[i]];
            m[0] += y;
            m[1] += s.data(RealField::P)[i];
            m[2] += 1;
        }
    }
    Real se = 0;
    for (const auto& [id, m] : mean) {
        const Real y = m[0] / m[2], p = m[1] / m[2];
        if (y > kLevel - 3 * kL0) continue;
        se += (p - kRhoG * (kLevel - y)) * (p - kRhoG * (kLevel - y));
        ++r.interior;
    }
    r.rms_u = std::sqrt(sum_u2 / static_cast<Real>(std::max<long>(samples, 1)));
    r.rms_p = std::sqrt(se / std::max(r.interior, 1)) / (kRhoG * kLevel);
    r.fluid1 = sim.count(Kind::Fluid);
    return r;
}
}  // namespace

TEST(Water, StillWaterOverASlopeAStepAndASubmergedBoxStaysStill) {
    // Started hydrostatic, the water keeps its place: over 3 s (about 14 periods of the tank's
    // slowest seiche, 150 acoustic crossings of the 0.4 m depth) no fluid particle enters a
    // solid and none is lost, and the solids add no motion to what the same water in the flat
    // tank has. That reference is measured beside it, not assumed: a WC-MPS tank started on a
    // lattice never comes to rest (the particles leave the lattice for a disordered packing and
    // the shifting of the quiet preset keeps them moving): in the flat tank the RMS speed over
    // the last second is 0.027 m/s with the quiet preset and 0.049 m/s plain, far above the
    // acoustic velocity of the start's pressure error, 0.02 g H / c0 = 3.9 mm/s. Measured with
    // the solids: 0.0274 against 0.0267 m/s (quiet), 0.0488 against 0.0494 m/s (plain). Bounds:
    // the RMS speed within 1.2x the flat tank's, the fastest particle within 2x the flat tank's
    // fastest, the interior's pressure within 0.03 rho0 g H RMS of rho0 g (level - y) (the
    // still tank's 0.02 with the quiet preset, plus the corners).
    const std::string flat = kStillScene.substr(0, kStillScene.find("[water.pool]")) +
                             "[water.pool]\nx_min = 0.0\nx_max = 1.0\ny_max = 0.4\n" +
                             kStillScene.substr(kStillScene.find("[particles]"));
    const Stillness scene = still_run(kStillScene), tank = still_run(flat);
    std::printf(
        "still scene: %d fluid, RMS speed %.3g m/s (flat tank %.3g), fastest %.3g m/s "
        "(flat tank %.3g), pressure RMS departure %.3g of rho0 g H (flat tank %.3g)\n",
        scene.fluid0, scene.rms_u, tank.rms_u, scene.worst, tank.worst, scene.rms_p, tank.rms_p);
    EXPECT_EQ(scene.inside, 0) << "fluid particles inside a solid";
    EXPECT_EQ(scene.fluid1, scene.fluid0);
    EXPECT_LT(scene.rms_u, 1.2 * tank.rms_u);
    EXPECT_LT(scene.worst, 2 * tank.worst);
    EXPECT_LT(scene.rms_p, 0.03);
    EXPECT_GT(scene.interior, 2000);
}

}  // namespace wcmps
