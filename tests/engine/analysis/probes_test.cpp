// SPDX-License-Identifier: MIT
#include "engine/analysis/probes.hpp"

#include "tests/support/old_sensor.hpp"

#include <gtest/gtest.h>

#include <random>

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
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, 1.0, l0, DepthMethod::Surface), 0.23, 1e-12);
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, 1.0, l0, DepthMethod::Volume), 0.23, 1e-12);
    EXPECT_EQ(probe_depth(s, 0.5, 2 * l0, 1.0, l0, DepthMethod::Surface), 0.0);  // dry
}

TEST(Probes, SurfaceDepthIgnoresSprayAboveAGap) {
    const Real l0 = 0.01;
    ParticleStore s = column(0.0, 10, 10, l0);
    s.append(Kind::Fluid, 0.045, 0.40, -1);  // a drop far above
    s.append(Kind::Fluid, 0.055, 0.42, -1);
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, 1.0, l0, DepthMethod::Surface), 0.10, 1e-12);
    // The volume method counts the spray: (20 + 2) l0^2 / (2 l0).
    EXPECT_NEAR(probe_depth(s, 0.05, 2 * l0, 1.0, l0, DepthMethod::Volume), 0.11, 1e-12);
}

// The wall sensor (source = "wall") integrates the piecewise-linear interpolant of the wall
// layer's pressures along the wall: on a field linear in y (1000 Pa per row) it reads the value
// at the face's centre exactly, for faces spanning several particles, lying between two, or a
// point; dummies and the other wall are not read; beyond the column's ends the interpolant is
// held at the end value. The plain mean of the centres inside the face (the sensor before) reads
// 0 Pa for a face that holds no centre.
TEST(Probes, WallLayerSensorIntegratesTheInterpolatedWallPressureOverItsFace) {
    const Real l0 = 0.01, L = 1.0, top = 0.3;
    ParticleStore s;
    for (int j = 0; j < 30; ++j) {
        const Index i = s.append(Kind::Wall, L + 0.5 * l0, (j + 0.5) * l0, 0);
        s.data(RealField::P)[i] = 1000.0 * j;  // 1000 Pa per row: p(y) = 1e5 y - 500 Pa
        const Index d = s.append(Kind::Dummy, L + 1.5 * l0, (j + 0.5) * l0, 0);
        s.data(RealField::P)[d] = 1e9;  // dummies are not read
    }
    const auto read = [&](Real y, Real d) {
        return probe_wall_layer_pressure(s, sensor_face(WallSide::Right, L, top, y, d), l0);
    };
    EXPECT_NEAR(read(0.105, 0.05), 10000.0, 1e-9);  // five particles inside
    EXPECT_NEAR(read(0.1, 0.004), 9500.0, 1e-9);    // between the particles at 0.095, 0.105 m
    EXPECT_NEAR(read(0.1234, 0.0), 11840.0, 1e-9);  // a point
    EXPECT_NEAR(read(0.003, 0.0), 0.0, 1e-9);       // below the lowest particle: held
    EXPECT_EQ(probe_wall_layer_pressure(s, sensor_face(WallSide::Left, L, top, 0.105, 0.05), l0),
              0.0);  // no wall layer on the left in this store
    EXPECT_NEAR(test::probe_wall_layer_mean(s, WallSide::Right, L, 0.105, 0.05, l0), 10000.0, 1e-9);
    EXPECT_EQ(test::probe_wall_layer_mean(s, WallSide::Right, L, 0.1, 0.004, l0), 0.0);
}

namespace {
constexpr Real kRho0 = 1000, kG = 9.81;

/// A tank of length L [m] filled to H with a fluid lattice of spacing l0 (particles at the
/// cell centres, optionally displaced by up to `jitter` l0 in x and y), the hydrostatic pressure
/// rho0 g (H - y) at every particle; the wall layer of both walls and of the floor with the same
/// field and a dummy layer behind them with 1e9 Pa (the fluid sensor must read neither).
ParticleStore hydrostatic_tank(Real L, Real H, Real l0, Real jitter = 0) {
    ParticleStore s;
    std::mt19937 rng(11);
    std::uniform_real_distribution<Real> u(-jitter * l0, jitter * l0);
    const int nx = static_cast<int>(std::lround(L / l0)),
              ny = static_cast<int>(std::lround(H / l0));
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const Real y = (j + 0.5) * l0 + u(rng);
            const Index k = s.append(Kind::Fluid, (i + 0.5) * l0 + u(rng), y, -1);
            s.data(RealField::P)[k] = kRho0 * kG * (H - y);
        }
    for (int j = -1; j < ny + 10; ++j)
        for (const Real x : {-0.5 * l0, L + 0.5 * l0}) {
            const Real y = (j + 0.5) * l0;
            const Index w = s.append(Kind::Wall, x, y, 0);
            s.data(RealField::P)[w] = y < H ? kRho0 * kG * (H - y) : 0;
            const Index d = s.append(Kind::Dummy, x < 0 ? x - l0 : x + l0, y, 0);
            s.data(RealField::P)[d] = 1e9;
        }
    for (int i = 0; i < nx; ++i) {
        const Index w = s.append(Kind::Wall, (i + 0.5) * l0, -0.5 * l0, 0);
        s.data(RealField::P)[w] = kRho0 * kG * (H + 0.5 * l0);
        const Index d = s.append(Kind::Dummy, (i + 0.5) * l0, -1.5 * l0, 0);
        s.data(RealField::P)[d] = 1e9;
    }
    return s;
}
}  // namespace

// The fluid sensor on a hydrostatic field, p_f = rho0 g (H - y_f): every term of the Shepard sum
// p_f + rho0 g (y_f - y_k) equals rho0 g (H - y_k), so each face point reads the exact pressure
// whatever the weights (the one-sided support at the face, the support cut by the floor below
// y = re, particle disorder), and the midpoint rule averages a linear function exactly: the
// reading is rho0 g (H - y_m), y_m the centre of the face on the wall (a face reaching below the
// floor is cut at y = 0). Tolerance: round-off. |p| <= rho0 g H = 1962 Pa; each term carries a
// few ulp of that (about 1e-12 Pa) and the sums of about 25 weights per point and up to 12
// points keep it within 1e-10 Pa; the bound is 1e-9 Pa.
TEST(Probes, FluidSensorReadsAHydrostaticFieldExactlyForAnyDiameter) {
    const Real l0 = 0.01, L = 0.3, H = 0.2, top = 0.4;
    for (const Real jitter : {0.0, 0.3}) {
        const ParticleStore s = hydrostatic_tank(L, H, l0, jitter);
        for (const WallSide wall : {WallSide::Left, WallSide::Right})
            for (const Real d : {0.2, 0.5, 1.0, 3.0})
                for (const Real yc : {0.5, 1.0, 3.0, 10.0}) {
                    const SensorFace f = sensor_face(wall, L, top, yc * l0, d * l0);
                    const Real ym = std::max(yc - 0.5 * d, 0.0) * l0 + 0.5 * d * l0 -
                                    0.5 * std::max(0.5 * d - yc, 0.0) * l0;
                    EXPECT_NEAR(probe_wall_pressure(s, f, l0, 4 * l0, kRho0 * kG),
                                kRho0 * kG * (H - ym), 1e-9)
                        << "jitter " << jitter << " wall " << static_cast<int>(wall) << " D " << d
                        << " l0, y " << yc << " l0";
                }
    }
    // The face of a sensor of diameter 3 l0 centred 0.5 l0 above the floor is [0, 2 l0].
    const SensorFace f = sensor_face(WallSide::Right, L, top, 0.5 * l0, 3 * l0);
    EXPECT_EQ(f.face, L);
    EXPECT_EQ(f.y_lo, 0.0);
    EXPECT_NEAR(f.y_hi, 2 * l0, 1e-15);
}

// The wall sensor on the hydrostatic tank: the wall layer carries rho0 g (H - y_j) down to its
// corner particle at y = -l0/2, a linear field, which the interpolant reproduces exactly: every
// face reads rho0 g (H - y_m). Tolerance: round-off (|p| <= 2 kPa, a few ulp per segment).
TEST(Probes, WallLayerSensorReadsAHydrostaticFieldExactlyForAnyDiameter) {
    const Real l0 = 0.01, L = 0.3, H = 0.2, top = 0.4;
    const ParticleStore s = hydrostatic_tank(L, H, l0);
    for (const WallSide wall : {WallSide::Left, WallSide::Right})
        for (const Real d : {0.0, 0.2, 0.5, 1.0, 3.0})
            for (const Real yc : {0.5, 1.0, 3.0, 10.0}) {
                const SensorFace f = sensor_face(wall, L, top, yc * l0, d * l0);
                const Real ym = 0.5 * (f.y_lo + f.y_hi);
                EXPECT_NEAR(probe_wall_layer_pressure(s, f, l0), kRho0 * kG * (H - ym), 1e-9)
                    << "wall " << static_cast<int>(wall) << " D " << d << " l0, y " << yc << " l0";
            }
}

// The free surface and a dry wall. On the hydrostatic lattice the interpolation extrapolates
// rho0 g (H - y_k) < 0 above the surface; a point reads at least min(0, the lowest pressure of
// its support), here 0: the face [H - l0, H + l0] (8 midpoints, 4 in the water) reads the face
// mean of max(rho0 g (H - y), 0), rho0 g l0 / 4 exactly (the kink lies between two points). A
// face above the water but within re of it reads 0, as does one with no fluid within re. A
// fluid under tension (mps.clip_negative = false) is read as it is.
TEST(Probes, FluidSensorReadsZeroAboveTheWaterAndOnADryWall) {
    const Real l0 = 0.01, L = 0.3, H = 0.2, top = 0.4, re = 4 * l0, rg = kRho0 * kG;
    ParticleStore s = hydrostatic_tank(L, H, l0);
    EXPECT_NEAR(probe_wall_pressure(s, sensor_face(WallSide::Left, L, top, H, 2 * l0), l0, re, rg),
                rg * l0 / 4, 1e-9);
    EXPECT_EQ(
        probe_wall_pressure(s, sensor_face(WallSide::Left, L, top, H + 2 * l0, l0), l0, re, rg),
        0.0);
    EXPECT_EQ(
        probe_wall_pressure(s, sensor_face(WallSide::Left, L, top, H + 5 * l0, l0), l0, re, rg),
        0.0);
    // A sensor on a wall the water does not reach (the tank is 1 m long, the water 0.3 m).
    EXPECT_EQ(
        probe_wall_pressure(s, sensor_face(WallSide::Right, 1.0, top, 0.05, 0.09), l0, re, rg),
        0.0);
    for (Index i = 0; i < s.size(); ++i)
        s.data(RealField::P)[i] = -500;  // uniform tension, no gravity correction
    EXPECT_NEAR(probe_wall_pressure(s, sensor_face(WallSide::Left, L, top, 0.1, 0.02), l0, re, 0),
                -500.0, 1e-9);
}

// A sensor smaller than the particle spacing measures the water where it is wet (issue 22): a
// 4 mm sensor at l0 = 10 mm, centred between two rows of wall-layer particles, read 0 Pa for a
// whole run with the plain mean of the wall-layer centres inside it (none lies within 2 mm of
// it); the probe set's sensors, the default (the wall layer interpolated along the wall) and
// source = "fluid", read rho0 g (H - y) (the hydrostatic tank: exact to round-off, as above).
// Through ProbeSet, as a case runs it.
TEST(Probes, SmallWallPressureSensorReadsTheWaterWhereItIsWet) {
    const Real l0 = 0.01, L = 0.3, H = 0.2;
    const ParticleStore s = hydrostatic_tank(L, H, l0);
    CaseConfig c = default_config();
    c.spacing = l0;
    c.rho0 = kRho0;
    c.g = kG;
    c.tank.length = L;
    c.tank.height = 0.4;
    for (const PressureSource src : {PressureSource::Wall, PressureSource::Fluid})
        for (const WallSide wall : {WallSide::Left, WallSide::Right}) {
            ProbeConfig p = default_probe();
            p.name = "P" + std::to_string(c.probes.size());
            p.kind = ProbeKind::WallPressure;
            p.source = src;
            p.wall = wall;
            p.y = 0.1;  // m, between the wall particles at 0.095 and 0.105 m
            p.diameter = 0.004;
            c.probes.push_back(p);
        }
    SceneInfo scene;
    scene.length = L;
    const ProbeSet set(c, scene);
    const std::vector<Real> row = set.evaluate(s);
    ASSERT_EQ(row.size(), 6u);  // four sensors, two energies
    for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(row[static_cast<std::size_t>(k)], kRho0 * kG * (H - 0.1), 1e-9) << k;
    EXPECT_EQ(test::probe_wall_layer_mean(s, WallSide::Left, L, 0.1, 0.004, l0), 0.0);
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
    CaseConfig c = default_config();
    c.spacing = l0;
    ProbeConfig h = default_probe();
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

// A depth gauge within half its strip width of a wall: the strip is clipped to the water's side
// of the wall face and the water area divided by the clipped width. Columns of 0.23 m (left)
// and 0.17 m (right) against the walls of a 0.5 m tank, gauges of the default width 4 l0 at
// the wall, at a quarter and at half the width from it (strips of 2, 3 and 4 columns): each
// reads the column height (exact: the strip edges lie between particle columns). Before the
// clipping, the volume method read half the depth at the wall and 3/4 of it at a quarter width.
TEST(Probes, DepthGaugeNearAWallReadsTheColumnHeight) {
    const Real l0 = 0.01, L = 0.5, w = 4 * l0;
    ParticleStore s = column(0.0, 10, 23, l0);
    for (int j = 0; j < 17; ++j)
        for (int i = 0; i < 10; ++i)
            s.append(Kind::Fluid, L - (i + 0.5) * l0, (j + 0.5) * l0, -1);
    CaseConfig c = default_config();
    c.spacing = l0;
    std::vector<Real> expect;
    for (const DepthMethod m : {DepthMethod::Volume, DepthMethod::Surface})
        for (const Real d : {0.0, 0.25 * w, 0.5 * w}) {
            for (const bool left : {true, false}) {
                ProbeConfig p = default_probe();
                p.name = "H";
                p.kind = ProbeKind::Depth;
                p.method = m;
                p.x = left ? d : L - d;
                c.probes.push_back(p);
                expect.push_back(left ? 0.23 : 0.17);
            }
        }
    SceneInfo scene;
    scene.length = L;
    const ProbeSet set(c, scene);
    const std::vector<Real> row = set.evaluate(s);
    ASSERT_EQ(row.size(), expect.size() + 2);
    for (std::size_t k = 0; k < expect.size(); ++k)
        EXPECT_NEAR(row[k], expect[k], 1e-12) << "gauge " << k << " at x = " << c.probes[k].x;
}

TEST(Probes, SetColumnsNameProbeQuantityAndUnit) {
    CaseConfig c = default_config();
    c.spacing = 0.01;
    ProbeConfig a = default_probe();
    a.name = "H1";
    a.kind = ProbeKind::Depth;
    ProbeConfig b = default_probe();
    b.name = "P";
    b.kind = ProbeKind::WallPressure;
    ProbeConfig f = default_probe();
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
    CaseConfig c = default_config();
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
