// SPDX-License-Identifier: MIT
// The comparator methods in the engine (issue 6): implicit MPS (method.md §3) and IISPH
// (method.md §5) on the particles, walls and cell list of WC-MPS. Their kernels are tested in
// tests/kernels/ppe_test.cpp and iisph_test.cpp; here: the case keys, a still tank that must
// start hydrostatic, the detection of a solver that fails, and thread independence.
#include "engine/case/loader.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace wcmps {

namespace {
const std::string& kStill = test::kStillTank;

/// Mean pressure of the fluid in the bottom row (y < 1.2 l0) away from the side walls, and the
/// hydrostatic pressure rho0 g (0.3 m - y) at the row's mean height [Pa].
std::pair<Real, Real> bottom_row(const Simulation& sim) {
    const ParticleStore& s = sim.particles();
    Real p = 0, y = 0;
    int k = 0;
    for (Index i = 0; i < s.size(); ++i) {
        const Real xi = s.data(RealField::X)[i], yi = s.data(RealField::Y)[i];
        if (s.data(IntField::Kind)[i] != kFluid || yi > 0.012 || xi < 0.1 || xi > 0.3) continue;
        p += s.data(RealField::P)[i];
        y += yi;
        ++k;
    }
    return {p / k, 1000 * 9.81 * (0.3 - y / k)};
}

void run_until(Simulation& sim, Real t) {
    while (sim.time() < t - 1e-12)
        sim.step();
}
}  // namespace

TEST(MethodKeys, ImplicitMethodsRejectTheWcmpsRemedies) {
    // The remedies of method.md §4 act on the equation of state, which the implicit methods
    // do not have: asking for one must name the key, not be silently ignored.
    try {
        load_case_text(kStill, "still", ".", {"solver.method=mps", "remedies.shifting=2"});
        FAIL() << "accepted remedies.shifting with solver.method = mps";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("remedies.shifting"), std::string::npos) << e.what();
    }
    EXPECT_THROW(load_case_text(kStill, "still", ".", {"solver.method=lbm"}), std::exception);
    EXPECT_THROW(load_case_text(kStill, "still", ".",
                                {"implicit_mps.re_density=3.0", "implicit_mps.re_laplacian=2.5"}),
                 std::exception);
    const CaseConfig c = load_case_text(kStill, "still", ".", {"solver.method=iisph"});
    EXPECT_EQ(c.method, Method::Iisph);
}

TEST(ImplicitMps, DerivesTheCubicLatticeAndHasNoAcousticLimit) {
    const Simulation sim(load_case_text(
        kStill, "still", ".",
        {"solver.method=mps", "implicit_mps.re_density=2.1", "implicit_mps.re_laplacian=2.1"}));
    // w = (1 - r/re)^3 at re = 2.1 l0 on the square lattice: neighbours at l0, sqrt(2) l0 and
    // 2 l0, four of each.
    const auto w = [](double r) { return std::pow(1 - r / 2.1, 3); };
    EXPECT_NEAR(sim.derived().n0, 4 * (w(1) + w(std::sqrt(2.0)) + w(2)), 1e-12);
    EXPECT_TRUE(std::isinf(sim.derived().dt_acoustic));
    // At rest only the body-force limit 0.25 sqrt(l0/g) = 8e-3 s and time.dt_max = 1e-3 s act.
    EXPECT_DOUBLE_EQ(sim.next_dt(), 1e-3);
}

TEST(ImplicitMps, StillTankStartsHydrostatic) {
    // From an uncompressed lattice at rest the first Poisson solves must build the hydrostatic
    // pressure: after 30 steps (0.03 s) the bottom row is within 5 % of rho0 g (H - y). Runs of
    // this tank gave -1.5 % to +3 % over 0.015-0.06 s.
    Simulation sim(load_case_text(kStill, "still", ".", {"solver.method=mps"}));
    run_until(sim, 0.03);
    const auto [p, ph] = bottom_row(sim);
    EXPECT_NEAR(p / ph, 1.0, 0.05) << "bottom row " << p << " Pa, hydrostatic " << ph << " Pa";
    EXPECT_EQ(sim.solver_stats().solves, sim.steps());
    EXPECT_LE(sim.solver_stats().max_residual, 1e-9);  // implicit_mps.tolerance
    EXPECT_GT(sim.solver_stats().rows, 1000);          // 1200 fluid + wall-layer unknowns
}

TEST(ImplicitMps, StillTankHoldsHydrostaticPressureFor2s) {
    // The default implicit MPS (cubic weight, re = 3.1 l0): a 20 s run of this tank kept the
    // RMS departure from hydrostatic pressure at 1.3-2.5 % of rho0 g H (mean 1.6 %), against
    // 2.6 % for WC-MPS. At 2 s: the bottom row within 3 % of rho0 g (H - y); the fastest
    // particle (a jittering surface particle: 0.11-0.21 m/s over 0-2 s for implicit MPS and
    // WC-MPS alike) below 0.3 m/s; the water level (mean height of the 40 highest particles
    // plus l0/2) within l0/2 of 0.3 m.
    Simulation sim(load_case_text(kStill, "still", ".", {"solver.method=mps"}));
    run_until(sim, 2.0);
    const auto [p, ph] = bottom_row(sim);
    EXPECT_NEAR(p / ph, 1.0, 0.03) << "bottom row " << p << " Pa, hydrostatic " << ph << " Pa";
    EXPECT_LT(sim.u_max(), 0.3);
    std::vector<Real> ys;
    const ParticleStore& s = sim.particles();
    for (Index i = 0; i < s.size(); ++i)
        if (s.data(IntField::Kind)[i] == kFluid) ys.push_back(s.data(RealField::Y)[i]);
    std::sort(ys.rbegin(), ys.rend());
    Real top = 0;
    for (int k = 0; k < 40; ++k)
        top += ys[static_cast<std::size_t>(k)] / 40;
    EXPECT_NEAR(top + 0.005, 0.3, 0.005);
}

TEST(ImplicitMps, IterationCapBelowTheNeedIsASolverFailure) {
    Simulation sim(load_case_text(
        kStill, "still", ".",
        {"solver.method=mps", "implicit_mps.max_iterations=1", "implicit_mps.tolerance=1e-12"}));
    try {
        run_until(sim, 0.01);
        FAIL() << "a one-iteration solve to 1e-12 did not fail";
    } catch (const SimulationFailure& f) {
        EXPECT_EQ(f.failure().kind, "solver");
        EXPECT_NE(std::string(f.what()).find("implicit_mps.max_iterations"), std::string::npos);
    }
}

TEST(Iisph, IterationEndingFarAboveTheToleranceIsASolverFailure) {
    // One Jacobi sweep cannot bring the density error below 10 x 1e-6.
    Simulation sim(load_case_text(kStill, "still", ".",
                                  {"solver.method=iisph", "iisph.eta=1e-6",
                                   "iisph.max_iterations=1", "iisph.min_iterations=1"}));
    try {
        run_until(sim, 0.05);
        FAIL() << "no solver failure";
    } catch (const SimulationFailure& f) {
        EXPECT_EQ(f.failure().kind, "solver");
        EXPECT_NE(std::string(f.what()).find("iisph.max_iterations"), std::string::npos);
    }
}

TEST(Iisph, StalledStepIsRedoneWithHalfTheTimeStep) {
    // The still tank with the time-step cap lifted to 5 ms (the stability map's unstable
    // region): the Jacobi iteration stalls at the cap in the first steps. With iisph.retries the
    // step is redone with half the step and the run goes on, and the step grows back by 1.25x per
    // step; without, the run stops there.
    const std::vector<std::string> base = {"solver.method=iisph", "time.dt_max=0.005",
                                           "time.courant=0.5"};
    {
        Simulation sim(load_case_text(kStill, "still", ".", base));
        ASSERT_NO_THROW(run_until(sim, 0.2));
        EXPECT_GE(sim.solver_stats().retries, 1);
        EXPECT_LT(sim.dt_min(), 0.6 * sim.dt_max_seen());
        // Bounded, not accurate: at a 5 ms step the tank sloshes (bottom row 0.45 of
        // hydrostatic at 0.2 s), as the stability map shows for caps above 1 ms.
        EXPECT_LT(sim.u_max(), 1.0);
        EXPECT_LT(sim.peak_density_error(), 0.1);
        std::cout << "retries " << sim.solver_stats().retries << ", dt " << sim.dt_min() << "-"
                  << sim.dt_max_seen() << " s, u_max " << sim.u_max() << " m/s, peak density error "
                  << sim.peak_density_error() << "\n";
    }
    auto no_retry = base;
    no_retry.push_back("iisph.retries=0");
    Simulation sim(load_case_text(kStill, "still", ".", no_retry));
    try {
        run_until(sim, 0.2);
        FAIL() << "no solver failure without retries";
    } catch (const SimulationFailure& f) {
        EXPECT_EQ(f.failure().kind, "solver");
        EXPECT_LT(f.failure().t, 0.05);
    }
}

TEST(Iisph, MartinMoyceFrontIsNotThrownAheadWhenAStepLandsOnAnOutputTime) {
    // Martin & Moyce at a/20 with IISPH, stepping onto an output time every 5 ms as the runner
    // does. When the landing step was whatever remained (2.5 us before t = 0.04 s), the
    // pressure that removes the density error within that step reached 15.7 MPa and threw the
    // front particles from 0.7 to 4.6 m/s, and the run was lost by 0.26 s. The surge front of
    // the dam break moves at most at Ritter's 2 sqrt(g a) = 1.50 m/s: bound 2 m/s to 0.1 s.
    const std::string mm = std::string(WCMPS_SOURCE_DIR) + "/cases/martin_moyce_1952/case.toml";
    Simulation sim(
        load_case_file(mm, {"solver.method=iisph", "particles.spacing=0.0028575", "time.end=0.1"}));
    Real u_max = 0;
    for (int k = 1; k <= 20; ++k) {
        sim.set_stop(0.005 * k);
        run_until(sim, 0.005 * k);
        u_max = std::max(u_max, sim.u_max());
    }
    EXPECT_LT(u_max, 2.0);
    EXPECT_EQ(sim.solver_stats().retries, 0);
}

/// Extremes over 0.1 s <= t <= t_end of a still-tank run: the bottom-row pressure over the
/// hydrostatic one, and the fastest particle [m/s].
struct TankExtremes {
    Real p_lo = 1e30, p_hi = -1e30, u_max = 0;
};
TankExtremes run_tank(Simulation& sim, Real t_end) {
    TankExtremes e;
    while (sim.time() < t_end - 1e-12) {
        sim.step();
        if (sim.time() < 0.1) continue;
        const auto [p, ph] = bottom_row(sim);
        e.p_lo = std::min(e.p_lo, p / ph);
        e.p_hi = std::max(e.p_hi, p / ph);
        e.u_max = std::max(e.u_max, sim.u_max());
    }
    return e;
}

TEST(Iisph, StillTankHoldsHydrostaticPressureFor1s) {
    // The defaults (mean |density error| <= 0.01 %, XSPH 0.05, warm start 0.5): runs of this
    // tank kept the bottom row at 0.93-1.09 of rho0 g (H - y) and the fastest particle below
    // 0.17 m/s over 0.1-2 s (implicit MPS and WC-MPS: 0.11-0.21 m/s). Bounds: +-15 % and
    // 0.3 m/s, the implicit-MPS test's speed bound.
    Simulation sim(load_case_text(kStill, "still", ".", {"solver.method=iisph"}));
    const TankExtremes e = run_tank(sim, 1.0);
    EXPECT_GT(e.p_lo, 0.85);
    EXPECT_LT(e.p_hi, 1.15);
    EXPECT_LT(e.u_max, 0.3);
    // The iteration converges in the normal way: 36 iterations per step on average here (2 of
    // 1000 steps reached the cap of 100 with an error below 10 eta, which the engine accepts).
    EXPECT_LT(double(sim.solver_stats().iterations) / double(sim.solver_stats().solves), 60);
}

TEST(Iisph, PapersStopTestLetsTheStillTankSlosh) {
    // Why the defaults differ from Ihmsen et al. (2014): with their signed mean error and
    // eta = 0.1 % the stop test passes after 2-4 iterations while the rows over the floor are
    // compressed (expanding particles near the surface cancel them), and the same tank sloshes:
    // measured 0.05-3.4 of hydrostatic at the bottom and up to 2.2 m/s within 1 s, with or
    // without XSPH. Asserted with margin: the bottom row leaves +-50 % and a particle passes
    // 0.5 m/s.
    Simulation sim(
        load_case_text(kStill, "still", ".",
                       {"solver.method=iisph", "iisph.error_measure=signed", "iisph.eta=1e-3"}));
    const TankExtremes e = run_tank(sim, 1.0);
    EXPECT_TRUE(e.p_lo < 0.5 || e.p_hi > 1.5) << e.p_lo << " - " << e.p_hi;
    EXPECT_GT(e.u_max, 0.5);
}

TEST(Methods, ImplicitStepsAreIndependentOfTheThreadCount) {
    // Gather-form kernels, a row-parallel matrix assembly and Eigen's row-wise products: the
    // state after 20 steps must be bitwise the same on 1 and 2 threads.
    for (const char* m : {"solver.method=mps", "solver.method=iisph"}) {
        std::vector<std::vector<Real>> states;
        for (int threads : {1, 2}) {
            omp_set_num_threads(threads);
            Simulation sim(load_case_text(kStill, "still", ".", {m}));
            for (int k = 0; k < 20; ++k)
                sim.step();
            const ParticleStore& s = sim.particles();
            std::vector<Real> st;
            for (Index i = 0; i < s.size(); ++i)
                for (RealField f :
                     {RealField::X, RealField::Y, RealField::U, RealField::V, RealField::P})
                    st.push_back(s.data(f)[i]);
            states.push_back(st);
        }
        omp_set_num_threads(2);
        ASSERT_EQ(states[0].size(), states[1].size());
        EXPECT_TRUE(states[0] == states[1]) << m;
    }
}

}  // namespace wcmps
