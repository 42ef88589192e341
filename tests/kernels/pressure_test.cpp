// SPDX-License-Identifier: MIT
#include "kernels/pressure.hpp"

#include "engine/cell_list.hpp"
#include "kernels/kinds.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"
#include "tests/support/lattice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace wcmps::kernels {

TEST(Eos, TaitValues) {
    EosParams e;
    e.rho0 = 1000;
    e.c0 = 20;
    e.gamma = 7;
    EXPECT_DOUBLE_EQ(e.stiffness(), 1000.0 * 400.0 / 7.0);
    EXPECT_DOUBLE_EQ(tait_pressure(1.0, e), 0.0);
    EXPECT_NEAR(tait_pressure(1.01, e), 1000.0 * 400.0 / 7.0 * (std::pow(1.01, 7) - 1), 1e-9);
    // Linearised: p ~ c0^2 (rho - rho0) for a small compression.
    EXPECT_NEAR(tait_pressure(1.0001, e), 400.0 * 1000.0 * 1e-4, 0.1);
    e.gamma = 3;  // general exponent path
    EXPECT_NEAR(tait_pressure(1.02, e), 1000.0 * 400.0 / 3.0 * (std::pow(1.02, 3) - 1), 1e-9);
}

TEST(Eos, FreeSurfaceClippingAndDummies) {
    EosParams e;
    e.n0 = 4.0;
    e.beta = 0.97;
    e.c0 = 10;
    const Real nd[5] = {4.0 * 1.01, 4.0 * 0.96, 4.0 * 0.99, 4.0 * 1.01, 4.0 * 1.01};
    const std::int32_t kind[5] = {kFluid, kFluid, kFluid, kWall, kDummy};
    Real p[5];
    std::int32_t surf[5];
    equation_of_state(5, nd, kind, e, p, surf);
    EXPECT_NEAR(p[0], tait_pressure(1.01, e), 1e-9);
    EXPECT_EQ(surf[0], 0);
    EXPECT_EQ(p[1], 0.0);  // n* < beta n0: free surface
    EXPECT_EQ(surf[1], 1);
    EXPECT_EQ(p[2], 0.0);  // beta n0 < n* < n0: negative pressure clipped
    EXPECT_EQ(surf[2], 0);
    EXPECT_NEAR(p[3], tait_pressure(1.01, e), 1e-9);  // wall layer: EOS
    EXPECT_EQ(p[4], 0.0);  // dummies: 0 here, their wall parent's from dummy_pressure_from_parent
    e.clip_negative = false;
    equation_of_state(5, nd, kind, e, p, surf);
    EXPECT_NEAR(p[2], tait_pressure(0.99, e), 1e-9);
    EXPECT_LT(p[2], 0.0);
    EXPECT_EQ(p[4], 0.0);
}

TEST(DummyPressure, ParentPlusHydrostaticIncrementWhereWetted) {
    // ids 0: wall at y = 0 with p = 500 Pa; 1: dummy below it; 2: dry wall; 3: dummy below it.
    const std::int32_t kind[4] = {kWall, kDummy, kWall, kDummy};
    const std::int32_t parent[4] = {-1, 0, -1, 2};
    const Index index_of_id[4] = {0, 1, 2, 3};
    const Real y[4] = {0.0, -0.02, 0.0, -0.02};
    Real p[4] = {500, 0, 0, 7};
    dummy_pressure_from_parent(4, kind, parent, index_of_id, y, 1000 * 9.81, p);
    EXPECT_NEAR(p[1], 500 + 1000 * 9.81 * 0.02, 1e-9);
    EXPECT_EQ(p[3], 0.0);
}

namespace {
struct GradSetup {
    Real l0;
    test::Lattice lat;
    CubicWeight w;
    Real n0;
    std::vector<Real> p, pmin, nd, scratch;
    std::vector<Real> gx, gy;
    explicit GradSetup(const std::function<Real(Real, Real)>& f, Real spacing = 0.01)
        : l0(spacing),
          lat(30, 30, spacing, 4.2 * spacing),
          w(4 * spacing),
          n0(square_lattice_constants(w, spacing).n0) {
        p = lat.sample(f);
        pmin.resize(p.size());
        scratch.resize(p.size());
        nd.assign(p.size(), n0);
        gx.resize(p.size());
        gy.resize(p.size());
        neighbour_min(lat.size(), lat.x(), lat.y(), p.data(), lat.cells.view(), w.re, pmin.data());
    }
    void run(GradientForm f, Precision pr = Precision::Double) {
        GradientExtras ex;
        ex.p_over_n = scratch.data();  // read by PndWeighted only
        ex.precision = pr;
        pressure_gradient(f, lat.size(), lat.x(), lat.y(), p.data(), pmin.data(), nd.data(),
                          lat.store.data(IntField::Kind), lat.cells.view(), w, kDim / n0, gx.data(),
                          gy.data(), ex);
    }
};
}  // namespace

// Forms that reduce to sum p_j (...) plus a constant times sum (...) reproduce a linear field
// exactly on a lattice interior, where sum (r_j - r_i) w / r^2 = 0.
TEST(PressureGradient, ConsistentFormsAreExactForLinearFields) {
    GradSetup s([](Real x, Real y) { return 2000 - 9810 * y + 300 * x; });
    for (const GradientForm f : {GradientForm::Plain, GradientForm::MinI, GradientForm::Symmetric,
                                 GradientForm::CmpsI, GradientForm::PndWeighted}) {
        s.run(f);
        for (const Index i : s.lat.interior(8 * s.l0)) {
            EXPECT_NEAR(s.gx[static_cast<std::size_t>(i)], 300, 1e-6) << static_cast<int>(f);
            EXPECT_NEAR(s.gy[static_cast<std::size_t>(i)], -9810, 1e-6) << static_cast<int>(f);
        }
    }
}

// The same in single precision (solver.precision = "single"), to the float round-off. The
// lattice spans 0.3 m, so a coordinate relative to the centre of the box rounds by at most
// 2^-25 x 0.3 m = 9e-9 m, 9e-7 of l0, and a pair term P_ij e_ij dx_ij carries about 1e-6 of
// relative error. The symmetric, cmps_i and pnd sums add about 50 terms of up to
// 2 p_max / l0 = 1.2e6 Pa/m (p_max = 5900 Pa) that cancel to the gradient: as a random walk,
// sqrt(50) x 1.2 Pa/m x d/n0 = 3 Pa/m; plain and min subtract neighbouring pressures first
// (|P_ij| <= 4 l0 x 9810 Pa/m, 1/15 of that). Measured worst errors: 0.22-0.24 Pa/m (symmetric,
// pnd), 0.04 (cmps_i), 0.023 (min), 0.005 (plain); the double pass is exact to 1e-6. The
// tolerances sit 4x above the measured, so that losing a factor of the coordinates' precision
// (positions not centred, a conversion inside the pair loop) fails.
TEST(PressureGradient, SinglePrecisionIsExactForLinearFieldsToItsRoundOff) {
    GradSetup s([](Real x, Real y) { return 3000 - 9810 * y + 300 * x; });
    for (const GradientForm f : {GradientForm::Plain, GradientForm::MinI, GradientForm::Symmetric,
                                 GradientForm::CmpsI, GradientForm::PndWeighted}) {
        s.run(f, Precision::Single);
        const bool sum_form = f != GradientForm::Plain && f != GradientForm::MinI;
        const Real tol = sum_form ? 1.0 : 0.1;  // Pa/m
        Real worst = 0;
        for (const Index i : s.lat.interior(8 * s.l0)) {
            const auto k = static_cast<std::size_t>(i);
            worst = std::max({worst, std::abs(s.gx[k] - 300), std::abs(s.gy[k] + 9810)});
        }
        EXPECT_LT(worst, tol) << static_cast<int>(f);
        EXPECT_GT(worst, 0) << "single precision left no round-off: not the float pass";
    }
}

// The self pair's w / (r^2 + tiny) is 1 / tiny, and the sum forms multiply it by p_i + p_j
// before the factor dx = 0: with tiny = 1e-30 re^2 that product passed the float maximum
// (3.4e38) for p_i + p_j > 3.4e8 re^2 Pa, 1.4 kPa at l0 = 0.5 mm, and the target's gradient
// became NaN (Martin & Moyce at a/80 blew up so; CubicWeight::tiny_r2_single). Here l0 = 0.5 mm
// under 1 m of water (p about 9.8 kPa; the tank's extent 2,000 l0 is within what
// solver.precision = "auto" runs in single). The float round-off of a sum form grows with
// p / l0: the test above scaled by 2 x 9810 Pa / 5e-4 m over 2 x 5900 Pa / 0.01 m (33x) gives
// 8 Pa/m for its 0.24; measured worst 14 Pa/m (symmetric, pnd), 2.7 (cmps_i), 1.7 (min), 0.25
// (plain). The tolerances, 60 and 7 Pa/m (0.6 % and 0.07 % of the gradient), sit 4x above.
TEST(PressureGradient, SinglePrecisionStaysFiniteAndExactAtFineResolutionUnderHighPressure) {
    const Real l0 = 5e-4;
    GradSetup s([](Real x, Real y) { return 9810 * (1.0 - y) + 300 * x; }, l0);
    for (const GradientForm f : {GradientForm::Plain, GradientForm::MinI, GradientForm::Symmetric,
                                 GradientForm::CmpsI, GradientForm::PndWeighted}) {
        s.run(f, Precision::Single);
        const bool sum_form = f != GradientForm::Plain && f != GradientForm::MinI;
        Real worst = 0;
        for (const Index i : s.lat.interior(8 * s.l0)) {
            const auto k = static_cast<std::size_t>(i);
            ASSERT_TRUE(std::isfinite(s.gx[k]) && std::isfinite(s.gy[k])) << static_cast<int>(f);
            worst = std::max({worst, std::abs(s.gx[k] - 300), std::abs(s.gy[k] + 9810)});
        }
        EXPECT_LT(worst, sum_form ? 60.0 : 7.0) << static_cast<int>(f);
    }
}

// The pnd-weighted form divides p by n once per particle, into scratch that the caller owns:
// without it the call names what is missing instead of writing through a null pointer.
TEST(PressureGradient, PndWeightedFormWithoutScratchIsRefused) {
    GradSetup s([](Real, Real y) { return 9810 * (0.3 - y); });
    EXPECT_THROW(
        pressure_gradient(GradientForm::PndWeighted, s.lat.size(), s.lat.x(), s.lat.y(), s.p.data(),
                          s.pmin.data(), s.nd.data(), s.lat.store.data(IntField::Kind),
                          s.lat.cells.view(), s.w, 1.0, s.gx.data(), s.gy.data()),
        std::invalid_argument);
}

// The pairwise-antisymmetric Khayyer-Gotoh CMPS form subtracts p-hat_i + p-hat_j; for a linear
// field p_j - p-hat_j is the same constant for every interior particle, so the pair term is
// constant and its lattice sum vanishes: CMPS carries no force from a linear field on a perfect
// lattice (the reason the engine's default is the consistent variant cmps_i).
TEST(PressureGradient, KhayyerGotohCmpsVanishesForLinearFieldOnALattice) {
    GradSetup s([](Real, Real y) { return 5000 - 9810 * y; });
    s.run(GradientForm::Cmps);
    for (const Index i : s.lat.interior(8 * s.l0)) {
        EXPECT_NEAR(s.gx[static_cast<std::size_t>(i)], 0, 1e-6);
        EXPECT_NEAR(s.gy[static_cast<std::size_t>(i)], 0, 1e-6);
    }
}

TEST(PressureGradient, NeighbourMinimum) {
    GradSetup s([](Real x, Real y) { return 100 * x + 10 * y; });
    // p-hat is the minimum over the particle and its neighbours closer than re; lattice points
    // at r = re (within round-off, where w = 0) are not neighbours. Checked by brute force.
    for (const Index i : s.lat.interior(5 * s.l0)) {
        Real m = s.p[static_cast<std::size_t>(i)];
        for (Index j = 0; j < s.lat.size(); ++j) {
            const Real dx = s.lat.x()[j] - s.lat.x()[i], dy = s.lat.y()[j] - s.lat.y()[i];
            if (dx * dx + dy * dy < s.w.re2 * (1 - 1e-9))
                m = std::min(m, s.p[static_cast<std::size_t>(j)]);
        }
        EXPECT_DOUBLE_EQ(s.pmin[static_cast<std::size_t>(i)], m);
    }
}

TEST(PressureGradient, RepulsiveFormsPushApartAPairNextToTheFreeSurface) {
    // A and B at distance l0 with p = 1000 Pa, and a free-surface particle C (p = 0) above
    // their midpoint, so that p-hat = 0: the symmetric and CMPS forms push A and B apart, with
    // equal and opposite x components (C's contributions mirror each other).
    ParticleStore st;
    st.append(Kind::Fluid, 0.0, 0.0, -1);
    st.append(Kind::Fluid, 0.01, 0.0, -1);
    st.append(Kind::Fluid, 0.005, 0.02, -1);
    const CellGrid grid(-0.1, -0.1, 0.1, 0.1, 0.05, CellOrder::Morton);
    CellList cl;
    cl.sort_and_build(grid, st, st.data(RealField::X), st.data(RealField::Y));
    const CubicWeight w(0.04);
    Real p[3], pmin[3] = {0, 0, 0}, nd[3] = {1, 1, 1}, gx[3], gy[3];
    Index a = -1, b = -1;
    for (Index i = 0; i < 3; ++i) {
        const Real x = st.data(RealField::X)[i], y = st.data(RealField::Y)[i];
        p[i] = y > 0.01 ? 0.0 : 1000.0;
        if (y < 0.01) (x < 0.005 ? a : b) = i;
    }
    for (const GradientForm f :
         {GradientForm::Symmetric, GradientForm::CmpsI, GradientForm::MinI}) {
        pressure_gradient(f, 3, st.data(RealField::X), st.data(RealField::Y), p, pmin, nd,
                          st.data(IntField::Kind), cl.view(), w, 1.0, gx, gy);
        // -grad p points away from the neighbour: grad p of the left particle points right.
        EXPECT_GT(gx[a], 0) << static_cast<int>(f);
        EXPECT_LT(gx[b], 0) << static_cast<int>(f);
        EXPECT_NEAR(gx[a], -gx[b], 1e-9 * std::abs(gx[a]));
    }
}

// remedies.wall_pressure = "fluid": the hydrostatic correction makes the Shepard mean exact
// for a hydrostatic fluid, wherever the wall particle sits under it (the mean of
// rho0 g (H - y_f) + rho0 g (y_f - y_w) is rho0 g (H - y_w) term by term); a wall particle
// with no fluid neighbour reads 0, the fluid and the dummies keep their pressure.
TEST(WallPressureFromFluid, ExactUnderAHydrostaticFluidZeroWhereDry) {
    const Real l0 = 0.01, re = 3.1 * l0, rho0_g = 9810, H = 0.25;
    test::Lattice lat(30, 26, l0, 1.05 * re, 0.1);  // jittered: any pair geometry
    lat.set_bottom_layers(2.5 * l0, 3.5 * l0);      // 3 dummy rows, 1 wall row
    std::int32_t* kind = lat.store.data(IntField::Kind);
    // The right third of the bottom stays dry: no fluid within re of its wall particles.
    for (Index i = 0; i < lat.size(); ++i)
        if (kind[i] == kFluid && lat.x()[i] > 0.2) kind[i] = kDummy;
    std::vector<Real> p = lat.sample([&](Real, Real y) { return rho0_g * (H - y); });
    for (Index i = 0; i < lat.size(); ++i)
        if (kind[i] == kWall) p[static_cast<std::size_t>(i)] = -123;  // must be overwritten
    std::vector<Real> out(p.size()), kind_real(p.size());
    kinds_as_real(lat.size(), kind, kind_real.data());
    wall_pressure_from_fluid(lat.size(), lat.x(), lat.y(), p.data(), kind_real.data(),
                             lat.cells.view(), CubicWeight(re), rho0_g, Real(0), false, out.data());
    int wet = 0, dry = 0;
    for (Index i = 0; i < lat.size(); ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (kind[i] != kWall) {
            EXPECT_EQ(out[k], p[k]);
        } else if (lat.x()[i] < 0.2 - re) {
            EXPECT_NEAR(out[k], rho0_g * (H - lat.y()[i]), 1e-9) << i;
            ++wet;
        } else if (lat.x()[i] > 0.2 + l0 + re) {
            EXPECT_EQ(out[k], 0.0) << i;
            ++dry;
        }
    }
    EXPECT_GT(wet, 10);
    EXPECT_GT(dry, 3);
}

TEST(BulkViscousPressure, SubtractsRho0ZetaDivUFromInteriorFluidOnly) {
    // p_i - coef div_i for interior fluid, clipped at p_min; surface, wall and dummy keep p.
    const std::int32_t kind[6] = {kFluid, kFluid, kFluid, kFluid, kWall, kDummy};
    const std::int32_t surf[6] = {0, 0, 0, 1, 0, 0};
    const Real div[6] = {-20, 0, 50, -20, -20, -20};   // [1/s]
    Real p[6] = {1000, 1000, 1000, 1000, 1000, 1000};  // [Pa]
    const Real coef = 1000 * 1.0 * 0.01 * 35;          // rho0 alpha l0 c0 = 350 Pa s
    bulk_viscous_pressure(6, kind, surf, div, coef, 0, p);
    EXPECT_DOUBLE_EQ(p[0], 1000 + 350 * 20);  // compression raises p
    EXPECT_DOUBLE_EQ(p[1], 1000);             // divergence-free: unchanged
    EXPECT_DOUBLE_EQ(p[2], 0);                // 1000 - 17500 clipped
    EXPECT_DOUBLE_EQ(p[3], 1000);             // free surface
    EXPECT_DOUBLE_EQ(p[4], 1000);
    EXPECT_DOUBLE_EQ(p[5], 1000);
    Real q[1] = {1000};
    const Real d1[1] = {50};
    const std::int32_t k1[1] = {kFluid}, s1[1] = {0};
    bulk_viscous_pressure(1, k1, s1, d1, coef, -std::numeric_limits<Real>::infinity(), q);
    EXPECT_DOUBLE_EQ(q[0], 1000 - 350 * 50);  // without clipping
}

}  // namespace wcmps::kernels
