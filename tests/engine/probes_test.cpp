// SPDX-License-Identifier: MIT
#include "engine/probes.hpp"

#include <gtest/gtest.h>

namespace wcmps {

namespace {
/// A water column of `rows` x `cols` particles at lattice spacing l0 from x0, plus extras.
ParticleStore column(Real x0, int cols, int rows, Real l0) {
    ParticleStore s;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i)
            s.append(Kind::Fluid, x0 + (i + 0.5) * l0, (j + 0.5) * l0, -1);
    return s;
}
}  // namespace

TEST(Probes, DepthOfALatticeColumnIsItsHeight) {
    const Real l0 = 0.01;
    ParticleStore s = column(0.0, 10, 23, l0);
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, l0, DepthMethod::Surface), 0.23, 1e-12);
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, l0, DepthMethod::Volume), 0.23, 1e-12);
    EXPECT_EQ(probe_depth(s, 0.5, 2 * l0, l0, DepthMethod::Surface), 0.0);  // dry
}

TEST(Probes, SurfaceDepthIgnoresSprayAboveAGap) {
    const Real l0 = 0.01;
    ParticleStore s = column(0.0, 10, 10, l0);
    s.append(Kind::Fluid, 0.045, 0.40, -1);  // a drop far above
    s.append(Kind::Fluid, 0.055, 0.42, -1);
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, l0, DepthMethod::Surface), 0.10, 1e-12);
    // The volume method counts the spray: (20 + 2) l0^2 / (2 l0).
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, l0, DepthMethod::Volume), 0.11, 1e-12);
}

TEST(Probes, WallPressureAveragesOverTheSensorDiameter) {
    const Real l0 = 0.01, L = 1.0;
    ParticleStore s;
    for (int j = 0; j < 30; ++j) {
        const Index i = s.append(Kind::Wall, L + 0.5 * l0, (j + 0.5) * l0, 0);
        s.data(RealField::P)[i] = 1000.0 * j;  // 1000 Pa per row
        const Index d = s.append(Kind::Dummy, L + 1.5 * l0, (j + 0.5) * l0, 0);
        s.data(RealField::P)[d] = 1e9;  // dummies are not read
    }
    // Sensor centred at 0.105 m, diameter 0.05 m: rows 8..12 (y = 0.085 .. 0.125): 10000 Pa.
    EXPECT_NEAR(probe_wall_pressure(s, WallSide::Right, L, 0.105, 0.05, l0, PressureSource::Wall),
                10000.0, 1e-9);
    EXPECT_EQ(probe_wall_pressure(s, WallSide::Left, L, 0.105, 0.05, l0, PressureSource::Wall),
              0.0);
}

TEST(Probes, FrontSkipsIsolatedDrops) {
    const Real l0 = 0.01;
    ParticleStore s = column(0.0, 30, 5, l0);
    s.append(Kind::Fluid, 0.60, 0.005, -1);  // an isolated drop ahead of the front
    EXPECT_NEAR(probe_front(s, l0), 0.295, 1e-12);
    s.append(Kind::Fluid, 0.61, 0.005, -1);  // now a pair: it counts
    EXPECT_NEAR(probe_front(s, l0), 0.61, 1e-12);
}

TEST(Probes, ColumnHeightReadsTheStripAtTheWall) {
    // A residual column of 0.3 m at the left wall and a 0.05 m layer beyond: the column-height
    // gauge takes the strip [0, 4 l0] next to the wall.
    const Real l0 = 0.01;
    ParticleStore s = column(0.0, 6, 30, l0);
    for (int j = 0; j < 5; ++j)
        for (int i = 6; i < 40; ++i)
            s.append(Kind::Fluid, (i + 0.5) * l0, (j + 0.5) * l0, -1);
    CaseConfig c;
    c.spacing = l0;
    ProbeConfig h;
    h.name = "H";
    h.kind = ProbeKind::ColumnHeight;
    h.wall = WallSide::Left;
    c.probes = {h};
    SceneInfo scene;
    scene.length = 1.0;
    const ProbeSet set(c, scene);
    EXPECT_NEAR(set.evaluate(s)[0], 0.30, 1e-12);
    EXPECT_EQ(set.columns()[1], "H_height_m");
}

TEST(Probes, SetColumnsNameProbeQuantityAndUnit) {
    CaseConfig c;
    c.spacing = 0.01;
    ProbeConfig a;
    a.name = "H1";
    a.kind = ProbeKind::Depth;
    ProbeConfig b;
    b.name = "P";
    b.kind = ProbeKind::WallPressure;
    ProbeConfig f;
    f.name = "front";
    f.kind = ProbeKind::Front;
    c.probes = {a, b, f};
    SceneInfo scene;
    scene.length = 1;
    const ProbeSet set(c, scene);
    const std::vector<std::string> expect{"t_s",       "H1_depth_m",    "P_pressure_Pa",
                                          "front_x_m", "E_kin_J_per_m", "E_pot_J_per_m"};
    EXPECT_EQ(set.columns(), expect);
}

TEST(Probes, FluidEnergyOfAColumnIsRhoGLHSquaredOverTwo) {
    // A lattice column L x H = 0.2 m x 0.3 m at spacing l0, particles at the cell centres: the
    // potential energy sum m g y_j with m = rho0 l0^2 is the integral rho0 g L H^2 / 2 exactly
    // (the midpoint rule is exact for a linear integrand). Wall particles do not count.
    const Real l0 = 0.01, rho0 = 1000, g = 9.81, L = 0.2, H = 0.3;
    ParticleStore s = column(0.0, 20, 30, l0);
    s.append(Kind::Wall, 0.05, -0.005, -1);
    const Real m = rho0 * l0 * l0;
    MechanicalEnergy e = fluid_energy(s, m, g);
    EXPECT_NEAR(e.potential, rho0 * g * L * H * H / 2, 1e-9);  // 88.29 J/m
    EXPECT_EQ(e.kinetic, 0.0);
    // A uniform velocity (3, 4) m/s: E_kin = (rho0 L H) * 25 / 2.
    Real* u = s.data(RealField::U);
    Real* v = s.data(RealField::V);
    for (Index i = 0; i < s.size(); ++i) {
        u[i] = 3;
        v[i] = 4;
    }
    e = fluid_energy(s, m, g);
    EXPECT_NEAR(e.kinetic, rho0 * L * H * 12.5, 1e-9);  // 750 J/m
    // The probe set appends both, after the probes.
    CaseConfig c;
    c.spacing = l0;
    c.rho0 = rho0;
    c.g = g;
    const ProbeSet set(c, SceneInfo{});
    const std::vector<Real> row = set.evaluate(s);
    ASSERT_EQ(row.size(), 2u);
    EXPECT_NEAR(row[0], rho0 * L * H * 12.5, 1e-9);
    EXPECT_NEAR(row[1], rho0 * g * L * H * H / 2, 1e-9);
}

}  // namespace wcmps
