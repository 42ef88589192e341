// SPDX-License-Identifier: MIT
// The wall pressure sensor (engine/probes.cpp, probe_wall_pressure) in short simulations: in a
// still tank, sensors of any diameter at any height read the hydrostatic pressure within the
// particle field's own departure from it; on the Zhou case the interpolated sensor and the
// wall-layer average it replaced, evaluated on the same particle states.
#include "engine/case_loader.hpp"
#include "engine/probes.hpp"
#include "engine/signal.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"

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
    std::vector<Real> mean_error, se;   // [Pa]
    std::map<int, Real> row_departure;  // row j (y in [j l0, (j+1) l0)) -> [Pa]
};

StillTankSensors run_still_tank(Real l0, Real t_end) {
    // The shared still tank at the still_tank case's sound speed (cases/still_tank), on the
    // continuity PND with the walls and delta = 1 (the configuration whose particle field near
    // the floor is right; see the comment of the tests).
    CaseConfig c = load_case_text(test::kStillTank, "still", ".",
                                  {"eos.sound_speed=35", "particles.spacing=" + std::to_string(l0),
                                   "time.end=" + std::to_string(t_end), "remedies.pnd=continuity",
                                   "remedies.pnd_walls=true", "remedies.pnd_diffusion=1"});
    std::vector<Real> exact;
    StillTankSensors r;
    for (const WallSide wall : {WallSide::Left, WallSide::Right})
        for (const Real d : {0.2, 0.5, 1.0, 3.0})
            for (const Real y : {0.5, 1.0, 3.0, 10.0}) {
                ProbeConfig p;
                p.name = "P" + std::to_string(c.probes.size());
                p.kind = ProbeKind::WallPressure;
                p.wall = wall;
                p.y = y * l0;
                p.diameter = d * l0;
                c.probes.push_back(p);
                const SensorFace f =
                    sensor_face(wall, c.tank.length, c.tank.height, p.y, p.diameter);
                exact.push_back(c.rho0 * c.g * (kH - Real(0.5) * (f.y_lo + f.y_hi)));
                r.label.push_back(std::string(wall == WallSide::Left ? "left" : "right") + " D " +
                                  std::to_string(d) + " l0, y " + std::to_string(y) + " l0");
            }
    Simulation sim(c);
    const ProbeSet set(c, sim.derived().scene);
    const Real L = sim.derived().scene.length, re = c.re_over_l0 * l0, rg = c.rho0 * c.g;
    const std::size_t np = exact.size();
    std::vector<std::vector<Real>> batch_sum(np), batch_n(np);
    std::map<int, std::pair<Real, long>> rows;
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
    return r;
}

/// The assertions of the still-tank tests: the field near the walls within `field_bound` of
/// hydrostatic in every row a sensor's support reaches (rows 0 to 16: the highest sensor's face
/// ends at 11.5 l0, its support 4 l0 above), and every sensor's time-mean error within `tol`.
void expect_sensors_read_hydrostatic(const StillTankSensors& r, Real field_bound, Real tol) {
    for (const auto& [j, d] : r.row_departure) {
        std::printf("row %2d: particles within re of a wall depart by %+.1f Pa\n", j, d);
        if (j <= 16) {
            EXPECT_LT(std::abs(d), field_bound) << "row " << j;
        }
    }
    Real worst = 0, worst_se = 0;
    for (std::size_t k = 0; k < r.label.size(); ++k) {
        EXPECT_LT(std::abs(r.mean_error[k]), tol) << r.label[k];
        worst = std::max(worst, std::abs(r.mean_error[k]));
        worst_se = std::max(worst_se, r.se[k]);
    }
    std::printf("sensors: largest |time-mean error| %.1f Pa, largest standard error %.2f Pa\n",
                worst, worst_se);
}

}  // namespace

// Sensors of diameter 0.2, 0.5, 1 and 3 l0 centred 0.5, 1, 3 and 10 l0 above the floor on both
// walls of the still tank (0.4 m x 0.3 m of water, c0 = 35 m/s, hydrostatic start) read
// rho0 g (H - y_m), y_m the centre of the face on the wall (the 3 l0 sensor at 0.5 l0 is cut by
// the floor: its face is [0, 2 l0]), averaged over 0.4 s to the end.
//
// The tolerance. For a hydrostatic reference the reading's error is exactly the Shepard-
// weighted mean of the particles' own departures p_f - rho0 g (H - y_f) over its support (the
// hydrostatic correction of probes.cpp eq. (1) cancels the rest), so a sensor can be no closer
// to hydrostatic than the particle field it reads, and the bound is that field's departure plus
// the noise of a time mean: tol = B + 3 se, B the largest time-mean departure of the particles
// within re of a wall in the rows the supports reach, se the largest standard error of a
// sensor's time mean (batch means of 0.05 s). Sensor errors fail it: without the hydrostatic
// correction the reading is that of the support's centroid, 0.56 l0 above a face point 0.5 l0
// above the floor (55 Pa at l0 = 0.01 m); a face not cut at the floor reads 49 Pa off for the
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
// Measured with this configuration, window 0.4-1.0 s: the rows 0-16 within re of a wall depart
// by +2.2 to -17.0 Pa (the continuity PND's column sits a little low: -12 to -17 Pa from the
// 3rd to the 12th row); the sensors' time-mean errors are -2.0 Pa (0.5 l0) to -16.6 Pa (10 l0),
// the same on both walls and within 1 Pa across the diameters; noise (standard deviation) 8 Pa,
// se <= 2.3 Pa. B = 18 Pa (0.6 % of rho0 g H), tol = B + 3 se = 25 Pa.
TEST(ProbesPhysics, StillTankSensorsOfAnyDiameterReadHydrostaticAtL0Of10mm) {
    const StillTankSensors r = run_still_tank(0.01, 1.0);
    expect_sensors_read_hydrostatic(r, 18.0, 25.0);
}

// As above at l0 = 0.005 m (4800 fluid particles) to 0.8 s, window 0.4-0.8 s. Measured: rows
// 0-16 within re of a wall depart by -13.8 to -23.9 Pa (the column's offset, -21 to -24 Pa
// above the 4th row); sensors -14.6 Pa (0.5 l0) to -23.8 Pa (10 l0), both walls and all
// diameters within 0.5 Pa; noise 18 Pa, se <= 2.4 Pa. B = 25 Pa (0.85 % of rho0 g H), tol =
// B + 3 se = 32 Pa.
TEST(ProbesPhysics, StillTankSensorsOfAnyDiameterReadHydrostaticAtL0Of5mm) {
    const StillTankSensors r = run_still_tank(0.005, 0.8);
    expect_sensors_read_hydrostatic(r, 25.0, 32.0);
}

// The Zhou case's 90 mm sensor (probe P: right wall, y = 0.16 m) read by the interpolated fluid
// sensor (the default) and by the wall-layer average it replaced (source = "wall"), on the same
// particle states of a coarse run (l0 = 0.02 m, the case's quiet preset, to 1.5 s). Before the
// surge comes within re of the wall the sensor reads 0 Pa exactly (a dry wall). A 4 mm sensor
// at its centre (a fifth of l0, which the wall-layer average read 0 Pa for the whole run) reads
// the water at every step of 1.2-1.45 s (measured: at least 2129 Pa; mean 2771 Pa against the
// 90 mm sensor's 2786 Pa).
//
// "Unchanged" for a noisy impact signal: the 20 Hz low-passed series (as engine/validation.cpp
// compares them) differ by less than the run-to-run scatter of the old series itself, i.e. less
// than rerunning with other rounding changes it. Measured on five runs (c0 = 35, 35 +- 1e-4,
// 35 +- 2e-4 m/s) over 1.2-1.45 s, after the run-up has fallen back and a deep, slow layer lies
// on the wall: rms(lp new - lp old) 78-126 Pa (this run 85) against a run-to-run standard
// deviation of lp old of 130 Pa; mean(lp new - lp old) -28 to -74 Pa (this run -28) against a
// standard deviation of the five runs' window means of lp old of 80 Pa. Bounds: those two
// scatters, 130 and 80 Pa.
//
// Earlier the two are not the same, and the test does not claim they are (same five runs):
// - 0.66-0.85 s (impact and run-up): new - old -960 to -1190 Pa on the window mean (run-to-run
//   standard deviation of lp old 420 Pa). In front of the sensor runs a sheet one particle thick
//   (two or three at l0 = 0.01 m), all flagged free surface and set to p = 0 by the free-surface
//   rule, while the wall layer's own number density registers the sheet pressed against it.
// - 0.85-1.2 s: -116 to -166 Pa (scatter of the window means 41 Pa). The flow turning up the
//   wall makes the fluid pressure fall away from the wall (time means at l0 = 0.01 m, 0.85-1.2
//   s: 2782, 2760, 2650, 2525 Pa at 0.5, 1.5, 2.5, 3.5 l0 from it; the wall layer 2889 Pa): the
//   one-sided support averages that fall (about 90 Pa below the fluid extrapolated to the wall)
//   and the wall layer reads about 100 Pa above it.
// At l0 = 0.01 m (the case's resolution; five runs to 1.5 s) the same windows give -330 to -450,
// -125 to -166 and -40 to -48 Pa (the last beyond the scatter of the window means there, 33 Pa;
// rms 48-62 Pa against a run-to-run standard deviation of 72 Pa). Against the fluid's momentum
// (the force of the right wall = the left wall's force - dP_x/dt, low-passed), both sensors
// integrated over the whole wall (0-1.8 m) read less than the force that changes the fluid's
// momentum (the model's walls also act by collisions and viscosity, which no pressure sensor
// sees): 0.9-1.2 s 874 (new) and 889 (old) against 914 N/m,
// 0.6-0.7 s 428 and 528 against 618 N/m.
TEST(ProbesPhysics, ZhouSensorAgreesWithTheWallLayerAverageOnceTheRunUpHasFallen) {
    CaseConfig c =
        load_case_file(test::zhou_case_path(), {"particles.spacing=0.02", "time.end=1.5"});
    ProbeConfig small;  // a 4 mm sensor at the centre of the 90 mm one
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
    const Real l0 = c.spacing, L = sim.derived().scene.length, re = c.re_over_l0 * l0;
    std::vector<Real> t, p_new, p_old;
    long dry_steps = 0, late_steps = 0;
    Real small_min = 1e30, small_sum = 0, big_sum = 0;
    auto record = [&] {
        const ParticleStore& s = sim.particles();
        t.push_back(sim.time());
        const std::vector<Real> v = set.evaluate(s);
        p_new.push_back(v[k]);
        p_old.push_back(probe_wall_layer_pressure(s, WallSide::Right, L, 0.16, 0.09, l0));
        if (sim.time() >= 1.2 && sim.time() <= 1.45) {  // the wall is under a deep layer
            small_min = std::min(small_min, v[k4]);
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
    // The 4 mm sensor (a fifth of l0; the wall-layer average read it 0 Pa: no wall particle
    // centre lies within 2 mm of 0.16 m at l0 = 0.02 m) reads the water at every step once the
    // wall is under a deep layer; its time mean lies near that of the 90 mm sensor around it.
    std::printf("1.2-1.45 s: 4 mm sensor min %.0f Pa, mean %.0f Pa; 90 mm sensor mean %.0f Pa\n",
                small_min, small_sum / static_cast<Real>(late_steps),
                big_sum / static_cast<Real>(late_steps));
    EXPECT_GT(small_min, 0.0);
    // Uniform samples at output.probe_interval (linear between steps, as probes.csv), 20 Hz.
    const Real dt = c.probe_interval;
    std::vector<double> a, b;
    std::size_t j = 0;
    for (long n = 0; static_cast<Real>(n) * dt <= t.back(); ++n) {
        const Real ts = static_cast<Real>(n) * dt;
        while (j + 2 < t.size() && t[j + 1] < ts)
            ++j;
        const Real w = (ts - t[j]) / (t[j + 1] - t[j]);
        a.push_back(p_new[j] + w * (p_new[j + 1] - p_new[j]));
        b.push_back(p_old[j] + w * (p_old[j + 1] - p_old[j]));
    }
    const std::vector<double> la = signal::lowpass(a, 1 / dt, 20),
                              lb = signal::lowpass(b, 1 / dt, 20);
    double sum = 0, sum2 = 0;
    int n = 0;
    for (std::size_t i = 0; i < la.size(); ++i) {
        const double ts = static_cast<double>(i) * dt;
        if (ts < 1.2 || ts > 1.45) continue;
        sum += la[i] - lb[i];
        sum2 += (la[i] - lb[i]) * (la[i] - lb[i]);
        ++n;
    }
    const double mean = sum / n, rms = std::sqrt(sum2 / n);
    std::printf("1.2-1.45 s: lp new - lp old: mean %.1f Pa, rms %.1f Pa\n", mean, rms);
    EXPECT_LT(rms, 130.0);
    EXPECT_LT(std::abs(mean), 80.0);
}

}  // namespace wcmps
