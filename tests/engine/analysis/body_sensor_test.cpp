// SPDX-License-Identifier: MIT
// Sensors on any face of a body (engine/analysis/body_sensor.*) and gauges over a bed: on the
// tank's wall the reading of the tank's own sensor, on a submerged box's top hydrostatic, and a
// gauge over a sill the depth above its crest.
#include "engine/analysis/body_sensor.hpp"

#include "engine/analysis/probes.hpp"
#include "engine/case/loader.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wcmps {

namespace {
// Still water 0.4 m deep in a 1 m x 0.6 m tank around a box held under water, l0 = 0.01 m, with
// a sensor of 3 cm on the tank's right wall given both ways, and one on the box's top.
const std::string kSensors = test::kPoolWithBox + R"(
[probes.wall]
kind = "wall_pressure"
wall = "right"
y = 0.1
diameter = 0.03
[probes.tank]
kind = "wall_pressure"
solid = "tank"
at = [1.003, 0.1]
diameter = 0.03
[probes.top]
kind = "wall_pressure"
solid = "block"
at = [0.4, 0.225]
diameter = 0.03
[probes.top_fluid]
kind = "wall_pressure"
solid = "block"
at = [0.4, 0.22]
diameter = 0.03
source = "fluid"
)";
constexpr Real kRhoG = 1000 * 9.81, kH = 0.4;
}  // namespace

TEST(BodySensor, IsSnappedToTheFaceWithItsNormal) {
    const CaseConfig c = load_case_text(kSensors, "s.toml", ".", {});
    const ProbeConfig& tank = c.probes[0];  // name order: tank, top, top_fluid, wall
    EXPECT_EQ(tank.name, "tank");
    EXPECT_NEAR(tank.face_point[0], 1.0, 1e-12);
    EXPECT_NEAR(tank.face_point[1], 0.1, 1e-12);
    EXPECT_NEAR(tank.face_normal[0], 1.0, 1e-12);  // from the water into the wall
    const ProbeConfig& top = c.probes[1];
    EXPECT_NEAR(top.face_point[1], 0.22, 1e-12);
    EXPECT_NEAR(top.face_normal[1], -1.0, 1e-12);  // down into the box
    EXPECT_EQ(top.body, 2);
}

TEST(BodySensor, ReadsTheTankWallAsTheTanksOwnSensorAndTheBoxTopHydrostatic) {
    // On the tank's wall the two sensors read the same face of the same wall layer: equal to
    // round-off at every sample. On the box's top, time-averaged over 1.0-1.5 s: hydrostatic,
    // rho0 g (H - 0.22 m) = 1766 Pa, within the bound of a face's pressure under the quiet preset
    // (80 Pa, Loads.InStillWaterTheyAreTheHydrostaticIntegrals: the rows over a floor
    // read up to 2.7 % of rho0 g H high), from the wall layer and from the fluid. Measured:
    // 1832 and 1816 Pa; the tank's two sensors differ by 1.4e-12 Pa.
    Simulation sim(load_case_text(kSensors, "s.toml", ".", {}));
    const ProbeSet probes(sim.config(), sim.derived().scene);
    const auto cols = probes.columns();
    ASSERT_EQ(cols[1], "tank_pressure_Pa");
    ASSERT_EQ(cols[4], "wall_pressure_Pa");
    Real worst = 0, top = 0, top_fluid = 0;
    int n = 0;
    while (sim.time() < 1.5 - 1e-9) {
        sim.step();
        if (sim.steps() % 10 != 0) continue;
        const std::vector<Real> v = probes.evaluate(sim.particles());
        worst = std::max(worst, std::abs(v[0] - v[3]));
        if (sim.time() < 1.0) continue;
        top += v[1];
        top_fluid += v[2];
        ++n;
    }
    ASSERT_GT(n, 50);
    top /= n;
    top_fluid /= n;
    const Real expected = kRhoG * (kH - 0.22);
    std::printf(
        "box top: wall %.1f Pa, fluid %.1f Pa, hydrostatic %.1f Pa; tank sensors differ by "
        "%.2g Pa\n",
        top, top_fluid, expected, worst);
    EXPECT_LT(worst, 1e-6);
    EXPECT_NEAR(top, expected, 80.0);
    EXPECT_NEAR(top_fluid, expected, 80.0);
}

TEST(BodySensor, AGaugeOverASillReadsTheDepthAboveItsCrest) {
    // Still water to 0.3 m over a sill 0.1 m high, at t = 0: the gauge on the crest reads
    // 0.2 m (the surface method: the top of the column above the crest; the volume method: the
    // water in its strip over the strip's width), within half a spacing (the hydrostatic
    // compression lowers the top row by less than that).
    const std::string text = R"(
[case]
name = "bed"
[tank]
length = 1.0
height = 0.5
[water.pool]
shape = "fill"
seed = [0.2, 0.2]
level = 0.3
[solids.sill]
shape = "polygon"
points = [[0.4, 0.0], [0.5, 0.1], [0.6, 0.0]]
[particles]
spacing = 0.01
[time]
end = 0.1
[probes.crest]
kind = "depth"
x = 0.5
method = "surface"
[probes.crest_volume]
kind = "depth"
x = 0.5
)";
    const CaseConfig c = load_case_text(text, "b.toml", ".", {});
    EXPECT_NEAR(c.probes[0].bed, 0.1, 1e-12);
    Simulation sim(c);
    const ProbeSet probes(sim.config(), sim.derived().scene);
    const std::vector<Real> v = probes.evaluate(sim.particles());
    EXPECT_NEAR(v[0], 0.2, 0.005);
    EXPECT_NEAR(v[1], 0.2, 0.005);
}

}  // namespace wcmps
