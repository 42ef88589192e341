// SPDX-License-Identifier: MIT
// Physics of the WC-MPS time step: the time-step rule, hydrostatics of a still tank,
// conservation and boundedness of a coarse dam break, blow-up and escape detection, and
// independence of the thread count.
#include "engine/simulation.hpp"

#include "engine/case/loader.hpp"
#include "tests/support/cases.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace wcmps {

namespace {
// Plain WC-MPS unless a test sets remedies (tests/support/cases.hpp).
const std::string& kStill = test::kStillTankPlain;

std::string zhou_path() {
    return test::zhou_case_path();
}

Real total_energy(const Simulation& sim) {
    const ParticleStore& s = sim.particles();
    const Real m = sim.config().rho0 * sim.derived().l0 * sim.derived().l0;  // per unit depth
    Real e = 0;
    for (Index i = 0; i < s.size(); ++i) {
        if (s.data(IntField::Kind)[i] != kFluid) continue;
        const Real u = s.data(RealField::U)[i], v = s.data(RealField::V)[i];
        e += m * (0.5 * (u * u + v * v) + sim.config().g * s.data(RealField::Y)[i]);
    }
    return e;
}
}  // namespace

TEST(TimeStep, MinimumOfAcousticAdvectiveViscousAndBodyLimits) {
    const CaseConfig c = load_case_text(kStill, "still", ".", {"time.courant=0.25"});
    const Simulation sim(c);
    // At rest: acoustic 0.25 l0 / c0 = 1.25e-4 s binds (body: 0.25 sqrt(l0/g) = 8e-3 s,
    // viscous: 0.125 l0^2 / nu = 12.5 s).
    EXPECT_DOUBLE_EQ(sim.derived().dt_acoustic, 0.25 * 0.01 / 20.0);
    EXPECT_NEAR(sim.derived().dt_body, 0.25 * std::sqrt(0.01 / 9.81), 1e-15);
    EXPECT_DOUBLE_EQ(sim.next_dt(), 0.25 * 0.01 / 20.0);
    // A huge viscosity makes the viscous limit bind (0.125 l0^2 / nu = 2.5e-5 s < 1e-4 s).
    const Simulation visc(load_case_text(kStill, "still", ".", {"physics.viscosity=0.5"}));
    EXPECT_DOUBLE_EQ(visc.next_dt(), 0.125 * 0.01 * 0.01 / 0.5);
    // The last step lands on time.end exactly.
    Simulation sh(load_case_text(kStill, "still", ".", {"time.end=0.00015"}));
    sh.step();
    sh.step();
    EXPECT_DOUBLE_EQ(sh.time(), 0.00015);
}

TEST(TimeStep, ImplicitMethodsTakeTheLastStretchBeforeAnOutputInTwoEqualSteps) {
    // WC-MPS lands on an output time with whatever is left, however short. The implicit
    // methods split a stretch between one and two steps long in two halves: their pressure
    // grows as 1/dt^2, so no step may be much shorter than the CFL step.
    for (const std::string method : {"wcmps", "mps", "iisph"}) {
        Simulation sim(load_case_text(kStill, "still", ".", {"solver.method=" + method}));
        const Real dt = sim.next_dt();
        sim.set_stop(0.4 * dt);
        EXPECT_DOUBLE_EQ(sim.next_dt(), 0.4 * dt) << method;
        sim.set_stop(1.2 * dt);
        EXPECT_DOUBLE_EQ(sim.next_dt(), method == "wcmps" ? dt : 0.6 * dt) << method;
        sim.set_stop(2.5 * dt);
        EXPECT_DOUBLE_EQ(sim.next_dt(), dt) << method;
    }
}

TEST(Derived, SoundSpeedFromTheWaterHeightWhenAbsent) {
    const std::string text = kStill.substr(0, kStill.find("[eos]")) + "[time]\nend = 1.0\n";
    const Simulation sim(load_case_text(text, "still", "."));
    EXPECT_TRUE(sim.derived().c0_derived);
    EXPECT_NEAR(sim.derived().c0, 20 * std::sqrt(9.81 * 0.3),
                1e-12);  // 10 u_max, u_max = 2 sqrt(gH)
    EXPECT_NEAR(sim.derived().stiffness, 1000 * sim.derived().c0 * sim.derived().c0 / 7, 1e-6);
    EXPECT_NEAR(sim.derived().n0, 4.1983, 5e-5);
    EXPECT_EQ(sim.derived().scene.wall_layers, 4);
}

// A still tank holds p = rho0 g (H - y). WC-MPS pressure carries undamped acoustic and
// particle-scale noise (about 5 % of rho0 g H instantaneous RMS here, the subject of the
// oscillation statistics), so "settles" is judged on the pressure of each particle averaged over
// the last 0.5 s of a 1.5 s run (7 acoustic periods 4H/c0), below the surface layer of thickness
// re where the free-surface rule sets p = 0. Bounds: the mean within 2 % of hydrostatic, and an
// RMS departure below 4 % of rho0 g H. The RMS is dominated by the first two rows at the walls,
// where the fixed wall lattice and the compressed fluid lattice do not match (measured 2.6 % in
// all, 1.8 % in the interior); the surface must stay within half a spacing of H.
struct StillTankResult {
    Real rms;    ///< RMS departure from rho0 g (H - y) of the time-averaged pressure / (rho0 g H)
    Real ratio;  ///< mean pressure / mean hydrostatic pressure
    Real top;    ///< highest fluid particle centre at the end [m]
    int samples;
    Index fluid;
    Real top_mean;  ///< highest fluid particle centre, averaged over the last 0.5 s [m]
};

StillTankResult still_tank(std::vector<std::string> keys) {
    keys.push_back("time.end=1.5");
    Simulation sim(load_case_text(kStill, "still", ".", keys));
    const Real H = 0.3, rho_g = 1000 * 9.81;
    std::map<std::int32_t, std::array<Real, 3>> mean;  // id -> sum of y, p, samples
    Real top_sum = 0;
    int top_samples = 0;
    while (sim.time() < 1.5 - 1e-9) {
        sim.step();
        if (sim.time() < 1.0 || sim.steps() % 20 != 0) continue;
        const ParticleStore& s = sim.particles();
        Real top_now = 0;
        for (Index i = 0; i < s.size(); ++i) {
            if (s.data(IntField::Kind)[i] != kFluid) continue;
            top_now = std::max(top_now, s.data(RealField::Y)[i]);
            auto& m = mean[s.data(IntField::Id)[i]];
            m[0] += s.data(RealField::Y)[i];
            m[1] += s.data(RealField::P)[i];
            m[2] += 1;
        }
        top_sum += top_now;
        ++top_samples;
    }
    Real se = 0, sp = 0, sh = 0;
    int n = 0;
    for (const auto& [id, m] : mean) {
        const Real y = m[0] / m[2], p = m[1] / m[2];
        if (y > H - 0.05) continue;
        const Real ph = rho_g * (H - y);
        se += (p - ph) * (p - ph);
        sp += p;
        sh += ph;
        ++n;
    }
    Real top = 0;
    const ParticleStore& s = sim.particles();
    for (Index i = 0; i < s.size(); ++i)
        if (s.data(IntField::Kind)[i] == kFluid) top = std::max(top, s.data(RealField::Y)[i]);
    return {std::sqrt(se / std::max(n, 1)) / (rho_g * H),
            sp / sh,
            top,
            n,
            sim.count(Kind::Fluid),
            top_sum / std::max(top_samples, 1)};
}

/// The bounds of the continuity-PND still tanks below (their comments give the measured
/// values): RMS departure under rms_max of rho0 g H (0.01 for the continuity PND alone),
/// mean pressure within 2 %, the top row averaged over 1.0-1.5 s within 3/4 l0 of its start,
/// no particle lost.
void expect_continuity_hydrostatics(const StillTankResult& r, Real rms_max = 0.01) {
    const Real H = 0.3, l0 = 0.01;
    ASSERT_GT(r.samples, 800);
    EXPECT_LT(r.rms, rms_max) << "RMS departure from hydrostatics";
    EXPECT_NEAR(r.ratio, 1.0, 0.02) << "mean pressure / hydrostatic";
    EXPECT_NEAR(r.top_mean, H - l0 / 2, 0.75 * l0) << "free surface drifted";
    EXPECT_EQ(r.fluid, 1200);
}

TEST(StillTank, SettlesToHydrostaticPressure) {
    const StillTankResult r = still_tank({});
    const Real H = 0.3;
    ASSERT_GT(r.samples, 800);
    EXPECT_LT(r.rms, 0.04) << "RMS departure from hydrostatics";
    EXPECT_NEAR(r.ratio, 1.0, 0.02) << "mean pressure / hydrostatic";
    EXPECT_NEAR(r.top + 0.005, H, 0.005) << "free surface drifted";
    EXPECT_EQ(r.fluid, 1200);
}

// remedies.pnd_diffusion_correction = "gradient" (Antuono et al. 2010): the diffusion's pair
// term is corrected by the renormalised gradient of the continuity PND instead of the
// hydrostatic slope. It vanishes for a linear field, so with the walls on the continuity PND
// too and delta = 1 (the strongest diffusion allowed) the still tank must hold hydrostatics as
// the hydrostatic form does, far closer than plain WC-MPS (time-averaged RMS departure measured
// 0.0053 of rho0 g H; the hydrostatic form 0.0047, plain 0.025): bound 0.01, which a doubling
// fails. The mean pressure within 2 % (measured 0.995). The top row (centres at 0.295 m at the
// start) settles lower than plain's with either correction, averaged over 1.0-1.5 s 0.2905 m
// (gradient) and 0.2906 m (hydrostatic) against plain's 0.2930 m, and oscillates by +-1.5 mm
// about it; over 20 s the hydrostatic form ends at the start level
// (docs/notebook/2026-12-13-oscillations.md, still tank). Bound: the average within 3/4 l0 of the
// start, 0.2875 m; a particle layer lost would fail it.
TEST(StillTank, GradientCorrectedPndDiffusionKeepsHydrostatics) {
    const StillTankResult r =
        still_tank({"remedies.pnd=continuity", "remedies.pnd_walls=true",
                    "remedies.pnd_diffusion=1", "remedies.pnd_diffusion_correction=gradient"});
    expect_continuity_hydrostatics(r);
}

// remedies.pnd_diffusion_walls: the wall layer diffuses its continuity PND with its own delta
// (here 2, the fluid 0.3). The hydrostatic correction of the pair term holds for either delta,
// so the tank must keep hydrostatics as with one delta: bounds as in the test above. Measured:
// RMS departure 0.0059 of rho0 g H, mean ratio 0.992, top row averaged over 1.0-1.5 s 0.2952 m.
TEST(StillTank, WallsOwnPndDiffusionKeepsHydrostatics) {
    const StillTankResult r =
        still_tank({"remedies.pnd=continuity", "remedies.pnd_walls=true",
                    "remedies.pnd_diffusion=0.3", "remedies.pnd_diffusion_walls=2"});
    expect_continuity_hydrostatics(r);
}

// remedies.preset = "quiet" (the Zhou case's default: continuity PND 0.6 with the walls' delta
// 1, shifting 2, the corrected gradient over the symmetric gradient) must hold a still tank
// closer to hydrostatic than plain WC-MPS. Measured: RMS departure 0.0127 of rho0 g H, time-
// averaged over 1.0-1.5 s (plain 0.025, the continuity PND alone 0.005-0.006: shifting and the
// corrected gradient keep the particles moving, 0.15 J/m of kinetic energy over 20 s); bound
// 0.02, which a doubling fails and plain fails. Mean ratio 1.013 (within 2 %), top row averaged
// over 1.0-1.5 s 0.2948 m (within 3/4 l0 of its start). Over 20 s (docs/oscillations.md, "The quiet
// preset") the RMS departure is 0.026 in the case's own measure (plain 0.087) and the wall heights
// stay at 0.286-0.291 m. In double precision (solver.precision = "double"; the default, auto,
// takes single for WC-MPS: the test below).
TEST(StillTank, QuietPresetKeepsHydrostatics) {
    expect_continuity_hydrostatics(
        still_tank({"remedies.preset=quiet", "solver.precision=double"}), 0.02);
}

// The same in single precision (solver.precision = "single", which auto, the default, takes for
// WC-MPS: the four heavy passes in float).
// Their round-off (a few 1e-7 of each sum's scale, tests/kernels/) is far below what shifting and
// the corrected gradient stir, so the tank must hold as tightly. Measured: RMS departure 0.0132
// of rho0 g H (double 0.0127), mean ratio 1.013 (1.013), top row averaged over 1.0-1.5 s
// 0.2942 m (0.2948 m): bounds as the double test's.
TEST(StillTank, QuietPresetInSinglePrecisionKeepsHydrostatics) {
    const StillTankResult r = still_tank({"remedies.preset=quiet", "solver.precision=single"});
    expect_continuity_hydrostatics(r, 0.02);
}

// remedies.wall_pressure = "fluid": the wall layer reads the fluid's pressure (Shepard mean,
// hydrostatically corrected) instead of its own number density. The walls must still hold the
// water (no particle lost, surface within half a spacing of H), and the side-wall particles,
// averaged over the last 0.5 s as in SettlesToHydrostaticPressure, must read rho0 g (H - y)
// within 1.5 % of rho0 g H over 0.02-0.25 m (measured: 0.73 % at worst; a change that doubles
// it fails). With their own EOS
// (remedies.wall_pressure = "eos", the default) the worst is 14.9 %: the fixed wall lattice's
// number density does not follow the compressed fluid beside it.
TEST(StillTank, WallPressureFromTheFluidHoldsTheWaterAndReadsHydrostatic) {
    Simulation sim(
        load_case_text(kStill, "still", ".", {"time.end=1.5", "remedies.wall_pressure=fluid"}));
    const Real H = 0.3, rho_g = 1000 * 9.81;
    std::map<std::int32_t, std::array<Real, 3>> mean;  // wall id -> sum of y, p, samples
    while (sim.time() < 1.5 - 1e-9) {
        sim.step();
        if (sim.time() < 1.0 || sim.steps() % 20 != 0) continue;
        const ParticleStore& s = sim.particles();
        for (Index i = 0; i < s.size(); ++i) {
            const Real y = s.data(RealField::Y)[i];
            if (s.data(IntField::Kind)[i] != kWall || s.data(RealField::X)[i] > 0 || y < 0.02 ||
                y > 0.25)
                continue;
            auto& m = mean[s.data(IntField::Id)[i]];
            m[0] += y;
            m[1] += s.data(RealField::P)[i];
            m[2] += 1;
        }
    }
    ASSERT_GE(mean.size(), 20u);
    Real worst = 0;
    for (const auto& [id, m] : mean)
        worst = std::max(worst, std::abs(m[1] / m[2] - rho_g * (H - m[0] / m[2])) / (rho_g * H));
    EXPECT_LT(worst, 0.015) << "largest departure of a side-wall particle from hydrostatic";
    EXPECT_EQ(sim.count(Kind::Fluid), 1200);
    Real top = 0;
    const ParticleStore& s = sim.particles();
    for (Index i = 0; i < s.size(); ++i)
        if (s.data(IntField::Kind)[i] == kFluid) top = std::max(top, s.data(RealField::Y)[i]);
    EXPECT_NEAR(top + 0.005, H, 0.005) << "free surface drifted";
}

// A coarse dam break (Zhou, l0 = 0.02 m) keeps every particle and its mass, stays bounded and
// dissipates energy: kinetic + potential energy may not grow (the scheme has no energy source;
// 0.5 % allows for the weak compressibility's elastic energy).
TEST(CoarseDamBreak, ConservesParticlesAndMassAndStaysBounded) {
    CaseConfig c = load_case_file(
        zhou_path(), {"particles.spacing=0.02", "time.end=1.2", "remedies.preset=none"});
    Simulation sim(c);
    const Index n_fluid = sim.count(Kind::Fluid);
    EXPECT_EQ(n_fluid, 60 * 30);
    const Real e0 = total_energy(sim);
    Real peak_speed = 0;
    while (sim.time() < c.t_end - 1e-9) {
        sim.step();
        peak_speed = std::max(peak_speed, sim.u_max());
        EXPECT_LE(total_energy(sim), e0 * 1.005) << "energy grew at t = " << sim.time();
    }
    EXPECT_EQ(sim.count(Kind::Fluid), n_fluid);
    EXPECT_TRUE(sim.lost().empty());
    // Bounded: no particle faster than the free-fall speed from twice the column height
    // (sqrt(2 g 2H) = 4.9 m/s) plus the Ritter front speed 2 sqrt(gH) = 4.9 m/s.
    EXPECT_LT(peak_speed, 9.8);
    EXPECT_LT(sim.peak_density_error(), 0.1);
    const Real e1 = total_energy(sim);
    EXPECT_LT(e1, e0) << "a dam break must dissipate energy";
}

TEST(BlowUp, TooLowSoundSpeedIsDetectedAsADensityError) {
    CaseConfig c = load_case_file(
        zhou_path(), {"particles.spacing=0.03", "eos.sound_speed=1.0", "time.end=1.0"});
    Simulation sim(c);
    try {
        while (sim.time() < c.t_end)
            sim.step();
        FAIL() << "no blow-up detected";
    } catch (const SimulationFailure& e) {
        EXPECT_EQ(e.failure().kind, "density");
        EXPECT_NE(std::string(e.what()).find("exceeds limits.max_density_error"),
                  std::string::npos);
        EXPECT_GT(e.failure().t, 0.0);
        EXPECT_GE(e.failure().id, 0);
        EXPECT_LT(sim.last_good_time(), sim.time());
    }
}

TEST(Escape, ParticleThroughAWallStopsTheRunOrIsRemovedWithinTheBudget) {
    // A particle moved behind the left wall, outside the tank but inside the grid (the wall
    // itself stops real particles: see the next test): only the detection is tested here.
    for (const int budget : {0, 3}) {
        CaseConfig c = load_case_text(
            kStill, "still", ".",
            {"limits.max_lost_particles=" + std::to_string(budget), "mps.collision=false"});
        Simulation sim(c);
        ParticleStore& s = sim.particles();
        Index shot = -1;
        for (Index i = 0; i < s.size() && shot < 0; ++i)
            if (s.data(IntField::Kind)[i] == kFluid && s.data(RealField::X)[i] < 0.006 &&
                s.data(RealField::Y)[i] > 0.1)
                shot = i;
        ASSERT_GE(shot, 0);
        const std::int32_t id = s.data(IntField::Id)[shot];
        s.data(RealField::U)[shot] = -1.0;
        s.data(RealField::X)[shot] = -0.06;
        try {
            for (int k = 0; k < 20; ++k)
                sim.step();
            ASSERT_EQ(budget, 3) << "escape not detected";
            ASSERT_EQ(sim.lost().size(), 1u);
            EXPECT_EQ(sim.lost()[0].id, id);
            EXPECT_EQ(sim.lost()[0].reason, "through the left wall");
            EXPECT_LT(sim.lost()[0].x, -0.05);
            EXPECT_EQ(sim.count(Kind::Fluid), 1199);
        } catch (const SimulationFailure& e) {
            ASSERT_EQ(budget, 0) << e.what();
            EXPECT_EQ(e.failure().kind, "escape");
            EXPECT_EQ(e.failure().id, id);
            EXPECT_NE(std::string(e.what()).find("through the left wall"), std::string::npos);
        }
    }
}

TEST(Escape, WallFaceCollisionKeepsAParticleShotAtTheWallInside) {
    Simulation sim(load_case_text(kStill, "still", "."));
    ParticleStore& s = sim.particles();
    for (Index i = 0; i < s.size(); ++i)
        if (s.data(IntField::Kind)[i] == kFluid && s.data(RealField::X)[i] < 0.006)
            s.data(RealField::U)[i] = -3.0;  // the whole first column into the left wall
    for (int k = 0; k < 200; ++k)
        sim.step();
    EXPECT_TRUE(sim.lost().empty());
    EXPECT_EQ(sim.count(Kind::Fluid), 1200);
}

// Gather-form kernels and a stable counting sort: a whole run gives bitwise the same particles
// on 1 and 2 threads, plain, with the remedies on and with the quiet preset (the corrected
// gradient's element-wise loop differed in the last bit before its products were written as
// explicit fma).
TEST(Threads, WholeRunIsIndependentOfTheThreadCount) {
    const std::vector<std::vector<std::string>> variants{
        {"remedies.preset=none"},
        {"remedies.preset=none", "remedies.pnd=continuity", "remedies.pnd_walls=true",
         "remedies.pnd_diffusion=0.6", "remedies.pnd_diffusion_walls=1", "remedies.shifting=2",
         "remedies.corrected_gradient=true"},
        {"remedies.preset=quiet"}};
    for (const auto& keys : variants) {
        auto all = keys;
        all.insert(all.end(), {"particles.spacing=0.03", "time.end=10"});
        const CaseConfig c = load_case_file(zhou_path(), all);
        auto run = [&](int threads) {
            omp_set_num_threads(threads);
            Simulation sim(c);
            for (int k = 0; k < 400; ++k)
                sim.step();
            return sim.particles();
        };
        const int nt = omp_get_max_threads();
        const ParticleStore a = run(1), b = run(2);
        omp_set_num_threads(nt);
        ASSERT_EQ(a.size(), b.size());
        for (const RealField f :
             {RealField::X, RealField::Y, RealField::U, RealField::V, RealField::P})
            for (Index i = 0; i < a.size(); ++i)
                ASSERT_EQ(a.data(f)[i], b.data(f)[i])
                    << info(f).name << ", remedies " << keys.size();
    }
}

TEST(ContinuityPnd, KernelRateStaysWithTheParticlesWhereTheDivergenceDrifts) {
    // remedies.pnd = continuity without diffusion on the coarse dam break to 0.5 s (the surge
    // runs over the dry bed). The continuity PND n_c is advanced from r* with u*, and the
    // summation n* is taken at the same r*. With the kernel rate (the exact time derivative of
    // the summation) the two part only where a particle left the surface (reset to n0), by the
    // collisions and by the time error: the run completes and n_c stays with the particles.
    // (With the corrected MPS divergence, removed, n_c drifted where the particles are
    // disordered until the run stopped at 0.178 s: docs/notebook/2026-12-18-removed-options.md.)
    auto run = [](Simulation& sim, Real t_end) {
        while (sim.time() < t_end - 1e-9)
            sim.step();
    };
    {
        const CaseConfig c =
            load_case_file(zhou_path(), {"particles.spacing=0.02", "time.end=0.5",
                                         "remedies.preset=none", "remedies.pnd=continuity",
                                         "remedies.pnd_diffusion=0", "time.courant=0.25"});
        Simulation sim(c);
        ASSERT_NO_THROW(run(sim, c.t_end));
        EXPECT_LT(sim.peak_density_error(), 0.1);
        const ParticleStore& s = sim.particles();
        std::vector<Real> d;  // |n_c - n*| / n0 over interior fluid particles
        for (Index i = 0; i < s.size(); ++i)
            if (s.data(IntField::Kind)[i] == kFluid && !s.data(IntField::Surface)[i])
                d.push_back(std::abs(s.data(RealField::NC)[i] - s.data(RealField::N)[i]) /
                            sim.derived().n0);
        ASSERT_GT(d.size(), 1000u);
        std::sort(d.begin(), d.end());
        // Measured at C = 0.25 (pinned: the time error grows with the step): median 0.0009, 90th
        // percentile 0.0089 (the surface resets, up to 1 - beta = 0.03, are in the top tenth);
        // at C = 0.6 0.0015 / 0.0147, at 0.8 0.0022 / 0.0196.
        EXPECT_LT(d[d.size() / 2], 0.002);
        EXPECT_LT(d[d.size() * 9 / 10], 0.015);
    }
}

}  // namespace wcmps
