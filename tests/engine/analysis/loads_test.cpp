// SPDX-License-Identifier: MIT
// The water's loads on bodies (engine/analysis/loads.*, method.md §7.4): the faces' shares of the
// outline, and in still water the hydrostatic integrals: the buoyancy of a submerged box and the
// force rho0 g H^2 / 2 on a tank wall.
#include "engine/analysis/loads.hpp"

#include "engine/case/loader.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wcmps {

namespace {
// The pool with the box of tests/support/cases.hpp.
const std::string& kBoxUnderWater = test::kPoolWithBox;
constexpr Real kRhoG = 1000 * 9.81, kH = 0.4, kL0 = 0.01;

bool right_wall(Real x, Real) {
    return x > 1.0 - 1e-9;
}
}  // namespace

TEST(Loads, TheFacesShareEachBodysWettedOutline) {
    // Every body's wall layer shares its wetted outline: the shares sum to its length.
    ParticleStore s;
    const CaseConfig c = load_case_text(kBoxUnderWater, "l.toml", ".", {});
    const SceneInfo info = build_scene(c, 0.04, 1e5, 1.18, s);
    Real box = 0, tank = 0;
    for (const FacePatch& f : info.faces) {
        (f.body == 2 ? box : tank) += f.length;
        EXPECT_GE(f.length, 0);
        EXPECT_LE(std::hypot(f.dx, f.dy), std::sqrt(2.0) * kL0);
    }
    EXPECT_NEAR(box, 2 * (0.1 + 0.07), 1e-12);
    EXPECT_NEAR(tank, 1.0 + 2 * 0.6, 1e-12);  // the floor and the two walls up to their top
}

TEST(Loads, InStillWaterTheyAreTheHydrostaticIntegrals) {
    // Averaged over 1.0-1.5 s (after the start's settling), on the tank's right wall and on the
    // submerged box (the default, quiet preset). Expected: rho0 g H^2 / 2 = 784.8 N/m on the
    // wall; on the box the buoyancy rho0 g V = 68.7 N/m up, no horizontal force, no moment about
    // its centre. The loads are exact sums of the wall layer's face pressures, so their errors
    // are those pressures': the tolerances come from what the still tank measures of them
    // (ProbesPhysics, probes_physics_test.cpp), not from this run.
    // - The wall: the wall layer's column departs by at most 0.6 % of rho0 g H there, and the
    //   surface settles up to 3/4 l0 below its start (StillTank tests; the force goes with H^2:
    //   2 x 0.75 l0 / H = 3.8 %). Bound 4 %. Measured 789.1 N/m (+0.55 %).
    // - The box: under the quiet preset the rows over a floor read up to +80 Pa (2.7 % of
    //   rho0 g H at H = 0.3 m) above hydrostatic, decaying to 0 by the 8th row; the box's top is
    //   such a floor. Bound per face that measured departure, 80 Pa: the buoyancy within that x the
    //   box's width, 0.1 m (8 N/m), the horizontal force within that x its height (5.6 N/m), the
    //   moment within the faces' bound x their lengths x their lever arms, 1.19 N m/m. Measured:
    //   the top face +91 Pa, the bottom -11 Pa, the sides +30 and +40 Pa: buoyancy 61.2 N/m (-11
    //   %), Fx -0.67 N/m, Mz -0.27 N m/m. (Plain WC-MPS: 70.5 N/m, +2.7 %; the wall's pressure from
    //   the fluid: 64.3 N/m, -6.3 %: how a wall forms its pressure is issue 34's.)
    Simulation sim(load_case_text(kBoxUnderWater, "l.toml", ".", {}));
    const SceneInfo& scene = sim.derived().scene;
    const auto by_id = patches_by_id(scene.faces);
    BodyLoad wall_sum, box_sum;
    int n = 0;
    while (sim.time() < 1.5 - 1e-9) {
        sim.step();
        if (sim.time() < 1.0 || sim.steps() % 10 != 0) continue;
        const BodyLoad w =
            body_load(sim.particles(), scene.faces, by_id, 0, {0, 0}, kRhoG, &right_wall);
        const BodyLoad b = body_load(sim.particles(), scene.faces, by_id, 2, {0.4, 0.185}, kRhoG);
        wall_sum.fx += w.fx;
        box_sum.fx += b.fx;
        box_sum.fy += b.fy;
        box_sum.mz += b.mz;
        ++n;
    }
    ASSERT_GT(n, 50);
    const Real wall = wall_sum.fx / n, bx = box_sum.fx / n, by = box_sum.fy / n,
               bm = box_sum.mz / n;
    std::printf(
        "still loads: right wall %.4g N/m (hydrostatic %.4g), box Fx %.4g Fy %.4g N/m "
        "(buoyancy %.4g), Mz %.4g N m/m\n",
        wall, kRhoG * kH * kH / 2, bx, by, kRhoG * 0.1 * 0.07, bm);
    EXPECT_NEAR(wall, kRhoG * kH * kH / 2, 0.04 * kRhoG * kH * kH / 2);
    const Real face = 80.0;  // the face pressure's error bound [Pa]
    EXPECT_NEAR(by, kRhoG * 0.1 * 0.07, face * 0.1);
    EXPECT_NEAR(bx, 0.0, face * 0.07);
    EXPECT_NEAR(bm, 0.0, face * (2 * 0.1 * 0.05 + 2 * 0.07 * 0.035));
}

}  // namespace wcmps
