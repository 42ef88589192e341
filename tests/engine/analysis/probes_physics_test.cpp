// SPDX-License-Identifier: MIT
// The wall pressure sensors (engine/analysis/probes.cpp: the wall layer's pressure interpolated
// along the wall, the default, and the fluid's interpolated onto the face) in short simulations: in
// a still tank, sensors of any diameter at any height read the hydrostatic pressure within the
// particle field's own departure from it; on the Zhou case the interpolated wall sensor and the
// plain mean of the wall-layer centres it replaced, evaluated on the same particle states.
#include "engine/analysis/probes.hpp"
#include "engine/analysis/signal.hpp"
#include "engine/case/loader.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"
#include "tests/support/old_sensor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace wcmps {

namespace {

constexpr Real kH = 0.3;                       // m, water depth of the still tank
constexpr Real kWindow0 = 0.4, kBatch = 0.05;  // s: start of the averaging window, batch length

/// A still tank's sensors: the time mean of (reading - exact) over [kWindow0, t_end] per
/// sensor, its standard error from batch means (batches of kBatch, longer than the tank's
/// acoustic period 4H/c0 = 0.034 s, so that they are close to independent), and the time-mean
/// departure p_f - rho0 g (H - y_f) of the fluid particles within re of either wall, by row.
struct StillTankSensors {
    std::vector<std::string> label;
    std::vector<PressureSource> source;
    std::vector<Real> mean_error, se;    // [Pa]
    std::map<int, Real> row_departure;   // fluid within re of a wall: row j (y in [j l0, (j+1) l0))
    std::map<int, Real> wall_departure;  // the wall-layer particles of the side walls, by row
};

StillTankSensors run_still_tank(Real l0, Real t_end) {
    // The shared still tank at the still_tank case's sound speed (cases/still_tank), on the
    // continuity PND with the walls and delta = 1 (the configuration whose particle field near
    // the floor is right; see the comment of the tests).
    CaseConfig c = load_case_text(
        test::kStillTank, "still", ".",
        {"eos.sound_speed=35", "particles.spacing=" + std::to_string(l0),
         "time.end=" + std::to_string(t_end), "remedies.preset=none", "remedies.pnd=continuity",
         "remedies.pnd_walls=true", "remedies.pnd_diffusion=1"});
    std::vector<Real> exact;
    StillTankSensors r;
    for (const PressureSource src : {PressureSource::Wall, PressureSource::Fluid})
        for (const WallSide wall : {WallSide::Left, WallSide::Right})
            for (const Real d : {0.2, 0.5, 1.0, 3.0})
                for (const Real y : {0.5, 1.0, 3.0, 10.0}) {
                    ProbeConfig p = default_probe();
                    p.name = "P" + std::to_string(c.probes.size());
                    p.kind = ProbeKind::WallPressure;
                    p.source = src;
                    r.source.push_back(src);
                    p.wall = wall;
                    p.y = y * l0;
                    p.diameter = d * l0;
                    c.probes.push_back(p);
                    const SensorFace f =
                        sensor_face(wall, c.tank.length, c.tank.height, p.y, p.diameter);
                    exact.push_back(c.rho0 * c.g * (kH - Real(0.5) * (f.y_lo + f.y_hi)));
                    r.label.push_back(std::string(src == PressureSource::Wall ? "wall" : "fluid") +
                                      " sensor, " + (wall == WallSide::Left ? "left" : "right") +
                                      " D " + std::to_string(d) + " l0, y " + std::to_string(y) +
                                      " l0");
                }
    Simulation sim(c);
    const ProbeSet set(c, sim.derived().scene);
    const Real L = sim.derived().scene.length, re = c.mps.re * l0, rg = c.rho0 * c.g;
    const std::size_t np = exact.size();
    std::vector<std::vector<Real>> batch_sum(np), batch_n(np);
    std::map<int, std::pair<Real, long>> rows, wall_rows;
    while (sim.time() < t_end - 1e-9) {
        sim.step();
        if (sim.time() < kWindow0) continue;
        const ParticleStore& s = sim.particles();
        const std::vector<Real> v = set.evaluate(s);
        const auto b = static_cast<std::size_t>((sim.time() - kWindow0) / kBatch);
        for (std::size_t k = 0; k < np; ++k) {
            if (batch_sum[k].size() <= b) {
                batch_sum[k].resize(b + 1, 0);
                batch_n[k].resize(b + 1, 0);
            }
            batch_sum[k][b] += v[k] - exact[k];
            batch_n[k][b] += 1;
        }
        for (Index i = 0; i < s.size(); ++i) {
            const Real x = s.data(RealField::X)[i], y = s.data(RealField::Y)[i];
            if (s.data(IntField::Kind)[i] == kWall && (x < 0 || x > L) && y < 20 * l0) {
                // A side wall's layer, and the corner particle below the floor (row -1).
                auto& q = wall_rows[static_cast<int>(std::floor(y / l0))];
                q.first += s.data(RealField::P)[i] - rg * (kH - y);
                ++q.second;
            }
            if (s.data(IntField::Kind)[i] != kFluid || (x > re && x < L - re) || y > 20 * l0)
                continue;
            auto& q = rows[static_cast<int>(y / l0)];
            q.first += s.data(RealField::P)[i] - rg * (kH - y);
            ++q.second;
        }
    }
    for (std::size_t k = 0; k < np; ++k) {
        // Batch means; the last batch may be short and is left out of the error estimate.
        std::vector<Real> m;
        for (std::size_t b = 0; b < batch_sum[k].size(); ++b)
            if (batch_n[k][b] > 0) m.push_back(batch_sum[k][b] / batch_n[k][b]);
        Real all = 0, n = 0;
        for (std::size_t b = 0; b < batch_sum[k].size(); ++b) {
            all += batch_sum[k][b];
            n += batch_n[k][b];
        }
        const std::size_t nb = m.size() - 1;  // whole batches
        Real mb = 0, vb = 0;
        for (std::size_t b = 0; b < nb; ++b)
            mb += m[b] / static_cast<Real>(nb);
        for (std::size_t b = 0; b < nb; ++b)
            vb += (m[b] - mb) * (m[b] - mb) / static_cast<Real>(nb - 1);
        r.mean_error.push_back(all / n);
        r.se.push_back(std::sqrt(vb / static_cast<Real>(nb)));
    }
    for (const auto& [j, q] : rows)
        r.row_departure[j] = q.first / static_cast<Real>(q.second);
    for (const auto& [j, q] : wall_rows)
        r.wall_departure[j] = q.first / static_cast<Real>(q.second);
    return r;
}

/// The assertions of the still-tank tests, for the sensors of one source: the field they read
/// within `field_bound` of hydrostatic in every row they reach, and every sensor's time-mean
/// error within `tol`. The fluid sensor reads the fluid within re of a wall, rows 0 to 16 (the
/// highest face ends at 11.5 l0, its support 4 l0 above); the wall sensor the wall layer's
/// particles next to its face, rows -1 (the corner particle) to 12.
void expect_sensors_read_hydrostatic(const StillTankSensors& r, PressureSource src,
                                     Real field_bound, Real tol) {
    const bool wall = src == PressureSource::Wall;
    for (const auto& [j, d] : wall ? r.wall_departure : r.row_departure) {
        std::printf("row %2d: %s depart by %+.1f Pa\n", j,
                    wall ? "the wall layer's particles" : "fluid particles within re of a wall", d);
        if (j <= (wall ? 12 : 16)) {
            EXPECT_LT(std::abs(d), field_bound) << "row " << j;
        }
    }
    Real worst = 0, worst_se = 0;
    for (std::size_t k = 0; k < r.label.size(); ++k) {
        if (r.source[k] != src) continue;
        EXPECT_LT(std::abs(r.mean_error[k]), tol) << r.label[k];
        worst = std::max(worst, std::abs(r.mean_error[k]));
        worst_se = std::max(worst_se, r.se[k]);
    }
    std::printf("%s sensors: largest |time-mean error| %.1f Pa, largest standard error %.2f Pa\n",
                wall ? "wall" : "fluid", worst, worst_se);
}

}  // namespace

// Sensors of diameter 0.2, 0.5, 1 and 3 l0 centred 0.5, 1, 3 and 10 l0 above the floor on both
// walls of the still tank (0.4 m x 0.3 m of water, c0 = 35 m/s, hydrostatic start) read
// rho0 g (H - y_m), y_m the centre of the face on the wall (the 3 l0 sensor at 0.5 l0 is cut by
// the floor: its face is [0, 2 l0]), averaged over 0.4 s to the end.
//
// The tolerance. For a hydrostatic reference the reading's error is exactly a weighted mean,
// with weights >= 0 that sum to 1, of the departures from hydrostatic of the particles it
// reads: for the wall sensor (source = "wall", probes.cpp eq. (2)) the wall layer's particles
// around its face (linear interpolation is exact for the linear hydrostatic field, so the face
// mean is the trapezoid-weighted mean of their departures p_j - rho0 g (H - y_j)); for the
// fluid sensor (eq. (1)) the fluid particles of its supports (the hydrostatic correction
// cancels the rest). So a sensor can be no closer to hydrostatic than the field it reads, and
// the bound is that field's departure plus the noise of a time mean: tol = B + 3 se, B the
// largest time-mean departure of the particles read, se the largest standard error of a
// sensor's time mean (batch means of 0.05 s). Sensor errors fail it: a wall sensor that read its
// face half a spacing off reads rho0 g l0 / 2 = 49 Pa off at l0 = 0.01 m; a fluid sensor
// without the hydrostatic correction reads the support's centroid, 0.56 l0 above a face point
// 0.5 l0 above the floor (55 Pa), and one whose face is not cut at the floor 49 Pa off for the
// 3 l0 sensor at 0.5 l0; a dry reading is 2.9 kPa off.
//
// Which scheme. The sensor is tested where the scheme's own field near the floor is right. The
// same sensors over 0.5-1.5 s at l0 = 0.01 m (time means, particles within 4 l0 of a wall):
// - plain WC-MPS (remedies.preset = "none"): the rows next to the floor alternate +190, -172,
//   -69, +45, -101 Pa (up to 6.5 % of rho0 g H = 2943 Pa; interior rows -58 to +36 Pa), and
//   the sensors read -113 to -9 Pa with a noise of 70-108 Pa (standard deviation);
// - the quiet preset: +80 Pa in the floor row (2.7 %), decaying to 0 by the 8th row; the
//   sensors read +75 Pa at 0.5 l0 and +44 Pa at 3 l0 (noise 17-31 Pa);
// - the continuity PND with the walls on it and delta = 1 (the still tanks of
//   simulation_test.cpp): within 13 Pa in every row (noise 12 Pa; over 0.4-1.0 s, below,
//   within 17 Pa). Tested here.
// The errors of the first two are the scheme's, not the sensor's: each sensor reads the
// Shepard mean of the departures of the particles around it.
//
// Measured with this configuration, window 0.4-1.0 s. Wall sensors: the wall layer's rows -1
// (the corner particle) to 12 depart by -2.5 to -17.3 Pa (the column sits a little low, as the
// fluid's); the sensors' time-mean errors are within 16.7 Pa, both walls, every diameter; se <=
// 3.9 Pa: B = 18 Pa (0.6 % of rho0 g H), tol = B + 3 se = 30 Pa. Fluid sensors: rows 0-16
// within re of a wall depart by +2.2 to -17.0 Pa; errors -2.0 Pa (0.5 l0) to -16.6 Pa (10 l0),
// within 1 Pa across the diameters; noise 8 Pa, se <= 2.3 Pa: B = 18 Pa, tol = 25 Pa.
TEST(ProbesPhysics, StillTankSensorsOfAnyDiameterReadHydrostaticAtL0Of10mm) {
    const StillTankSensors r = run_still_tank(0.01, 1.0);
    expect_sensors_read_hydrostatic(r, PressureSource::Wall, 18.0, 30.0);
    expect_sensors_read_hydrostatic(r, PressureSource::Fluid, 18.0, 25.0);
}

// As above at l0 = 0.005 m (4800 fluid particles) to 0.8 s, window 0.4-0.8 s. Measured, wall
// sensors: the wall layer's rows -1 to 12 depart by -15.3 to -24.2 Pa; sensors within 23.1 Pa;
// se <= 4.7 Pa: B = 25 Pa (0.85 % of rho0 g H), tol = B + 3 se = 39 Pa. Fluid sensors: rows
// 0-16 within re of a wall -13.8 to -23.9 Pa; sensors -14.6 Pa (0.5 l0) to -23.8 Pa (10 l0);
// se <= 2.4 Pa: B = 25 Pa, tol = 32 Pa.
TEST(ProbesPhysics, StillTankSensorsOfAnyDiameterReadHydrostaticAtL0Of5mm) {
    const StillTankSensors r = run_still_tank(0.005, 0.8);
    expect_sensors_read_hydrostatic(r, PressureSource::Wall, 25.0, 39.0);
    expect_sensors_read_hydrostatic(r, PressureSource::Fluid, 25.0, 32.0);
}

// The Zhou case's 90 mm sensor (probe P: right wall, y = 0.16 m) read by the interpolated
// wall-layer sensor (source = "wall", the default) and by the plain mean of the wall-layer
// centres inside it (the sensor before, probe_wall_layer_mean), on the same particle states of
// a run at the case's resolution (l0 = 0.01 m, its quiet preset) through the impact and the
// run-up, to 1.0 s.
//
// The old sensor did not read the face it was given: at l0 = 0.01 m the rounding of
// |0.205 - 0.16| <= 0.045 left the top centre out, so it averaged the 9 centres 0.115-0.195 m,
// the face [0.11, 0.20] m, 5 mm below the sensor. On that same face the new sensor reads the old
// series within the still-tank tolerance of the wall sensor at this l0 (30 Pa, the test above):
// measured rms of the 20 Hz low-passed difference 3.8 Pa over 0-1.5 s, 9.0 Pa in the impact
// (0.66-0.85 s), raw 14 and 35 Pa. On the face it is given, [0.115, 0.205] m, the new series
// differs from the old by that 5 mm: low-passed -169 Pa on average in the impact, -65 Pa in the
// run-up (0.85-1.2 s), -15 Pa after (1.2-1.45 s): the pressure falls with height, and the old
// sensor sat lower. That change is the old sensor's error, and the test prints it.
//
// Before the surge comes within re of the wall the sensor reads 0 Pa (the wall layer's
// free-surface rule). A 4 mm sensor at its centre (0.4 l0, which the old sensor read 0 Pa for
// the whole run: no centre within 2 mm of 0.16 m at l0 = 0.02 m, and at 0.01 m the centres
// 0.155 and 0.165 m lie 5 mm off) reads the wall between the two particles around it.
TEST(ProbesPhysics, ZhouSensorReadsTheOldSeriesOnTheOldFaceWithinTheStillTankTolerance) {
    CaseConfig c =
        load_case_file(test::zhou_case_path(), {"particles.spacing=0.01", "time.end=1.0"});
    ProbeConfig small = default_probe();  // a 4 mm sensor at the centre of the 90 mm one
    small.name = "P4";
    small.kind = ProbeKind::WallPressure;
    small.wall = WallSide::Right;
    small.y = 0.16;
    small.diameter = 0.004;
    c.probes.push_back(small);
    Simulation sim(c);
    const ProbeSet set(c, sim.derived().scene);
    const auto cols = set.columns();
    const auto col = std::find(cols.begin(), cols.end(), "P_pressure_Pa");
    const auto col4 = std::find(cols.begin(), cols.end(), "P4_pressure_Pa");
    ASSERT_NE(col, cols.end());
    ASSERT_NE(col4, cols.end());
    const auto k = static_cast<std::size_t>(col - cols.begin()) - 1;  // values omit t_s
    const auto k4 = static_cast<std::size_t>(col4 - cols.begin()) - 1;
    const Real l0 = c.spacing, L = sim.derived().scene.length, re = c.mps.re * l0;
    // The face the old sensor actually covered: the wall-layer centres (j + 1/2) l0 within
    // |y_j - 0.16| <= 0.045 m (as probe_wall_layer_mean selects them), each standing for l0 of
    // wall. At l0 = 0.01 m the rounding of |0.205 - 0.16| <= 0.045 leaves the top one out: 9
    // particles, 0.115-0.195 m, a face [0.11, 0.20] m centred 5 mm below the sensor.
    Real first = 1e30, last = -1e30;
    for (int j = 0; j < 1000; ++j) {
        const Real yj = (j + Real(0.5)) * l0;
        if (std::abs(yj - 0.16) <= Real(0.5) * 0.09) {
            first = std::min(first, yj);
            last = std::max(last, yj);
        }
    }
    SensorFace same = sensor_face(WallSide::Right, L, c.tank.height, 0.16, 0.09);
    same.y_lo = first - Real(0.5) * l0;
    same.y_hi = last + Real(0.5) * l0;
    std::printf("old sensor's face: %.4f-%.4f m\n", same.y_lo, same.y_hi);
    std::vector<Real> t, p_new, p_old, p_same;
    long dry_steps = 0, late_steps = 0;
    Real small_min = 1e30, small_sum = 0, big_sum = 0;
    auto record = [&] {
        const ParticleStore& s = sim.particles();
        t.push_back(sim.time());
        const std::vector<Real> v = set.evaluate(s);
        p_new.push_back(v[k]);
        p_old.push_back(test::probe_wall_layer_mean(s, WallSide::Right, L, 0.16, 0.09, l0));
        p_same.push_back(probe_wall_layer_pressure(s, same, l0));
        if (sim.time() >= 0.85 && sim.time() <= 1.0) {  // the wall is under the run-up
            small_min = std::min(small_min, v[k4]);
            // The old sensor of the same size holds no centre: 0 Pa under a metre of run-up.
            EXPECT_EQ(test::probe_wall_layer_mean(s, WallSide::Right, L, 0.16, 0.004, l0), 0.0);
            small_sum += v[k4];
            big_sum += v[k];
            ++late_steps;
        }
        Real xmax = 0;
        for (Index i = 0; i < s.size(); ++i)
            if (s.data(IntField::Kind)[i] == kFluid) xmax = std::max(xmax, s.data(RealField::X)[i]);
        if (xmax < L - re) {  // no fluid within re of the wall: a dry sensor reads 0 Pa
            EXPECT_EQ(p_new.back(), 0.0) << "t = " << sim.time();
            ++dry_steps;
        }
    };
    record();
    while (sim.time() < c.t_end - 1e-9) {
        sim.step();
        record();
    }
    EXPECT_GT(dry_steps, 1000);
    // The 4 mm sensor (0.4 l0; the old sensor read it 0 Pa: no wall-layer centre lies within
    // 2 mm of 0.16 m) reads the water at every step of the run-up; its time mean lies near that
    // of the 90 mm sensor around it.
    std::printf("0.85-1.0 s: 4 mm sensor min %.0f Pa, mean %.0f Pa; 90 mm sensor mean %.0f Pa\n",
                small_min, small_sum / static_cast<Real>(late_steps),
                big_sum / static_cast<Real>(late_steps));
    EXPECT_GT(small_min, 0.0);
    // Uniform samples at output.probe_interval (linear between steps, as probes.csv), 20 Hz.
    const Real dt = c.probe_interval;
    std::vector<double> a, b, e;
    std::size_t j = 0;
    for (long n = 0; static_cast<Real>(n) * dt <= t.back(); ++n) {
        const Real ts = static_cast<Real>(n) * dt;
        while (j + 2 < t.size() && t[j + 1] < ts)
            ++j;
        const Real w = (ts - t[j]) / (t[j + 1] - t[j]);
        a.push_back(p_new[j] + w * (p_new[j + 1] - p_new[j]));
        b.push_back(p_old[j] + w * (p_old[j + 1] - p_old[j]));
        e.push_back(p_same[j] + w * (p_same[j + 1] - p_same[j]));
    }
    const std::vector<double> la = signal::lowpass(a, 1 / dt, 20),
                              lb = signal::lowpass(b, 1 / dt, 20),
                              le = signal::lowpass(e, 1 / dt, 20);
    for (const auto& [w0, w1] :
         std::vector<std::pair<double, double>>{{0.0, 1.0}, {0.66, 0.85}, {0.85, 1.0}}) {
        double sum = 0, sum2 = 0, same2 = 0, same_raw2 = 0;
        int n = 0;
        for (std::size_t i = 0; i < la.size(); ++i) {
            const double ts = static_cast<double>(i) * dt;
            if (ts < w0 || ts > w1) continue;
            sum += la[i] - lb[i];
            sum2 += (la[i] - lb[i]) * (la[i] - lb[i]);
            same2 += (le[i] - lb[i]) * (le[i] - lb[i]);
            same_raw2 += (e[i] - b[i]) * (e[i] - b[i]);
            ++n;
        }
        const double on_old_face = std::sqrt(same2 / n);
        std::printf(
            "%.2f-%.2f s: on the old face, lp rms %.1f Pa (raw %.1f Pa); on the sensor's "
            "face, lp new - lp old: mean %.1f Pa, rms %.1f Pa\n",
            w0, w1, on_old_face, std::sqrt(same_raw2 / n), sum / n, std::sqrt(sum2 / n));
        EXPECT_LT(on_old_face, 30.0) << w0 << "-" << w1 << " s";
    }
}

}  // namespace wcmps
