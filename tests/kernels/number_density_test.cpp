// SPDX-License-Identifier: MIT
#include "kernels/number_density.hpp"

#include "kernels/kinds.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"
#include "tests/support/lattice.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace wcmps::kernels {

TEST(NumberDensity, InteriorOfTheLatticeIsN0) {
    const Real l0 = 0.01;
    test::Lattice lat(30, 30, l0, 4.2 * l0);
    const CubicWeight w(4 * l0);
    std::vector<Real> n(static_cast<std::size_t>(lat.size()));
    number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, n.data());
    const Real n0 = square_lattice_constants(w, l0).n0;
    const auto in = lat.interior(4 * l0);
    ASSERT_FALSE(in.empty());
    for (const Index i : in)
        EXPECT_NEAR(n[static_cast<std::size_t>(i)], n0, 1e-12);
}

TEST(NumberDensity, CornerHasAQuarterSupportAndEdgesHalf) {
    // A corner particle of a large lattice sees one quadrant (plus the two half-axes).
    const Real l0 = 1.0;
    test::Lattice lat(20, 20, l0, 4.2);
    const CubicWeight w(4.0);
    std::vector<Real> n(static_cast<std::size_t>(lat.size()));
    number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, n.data());
    Real quadrant = 0, axis = 0;
    for (int a = 1; a < 4; ++a)
        axis += w.of_r(a);
    for (int a = 1; a < 4; ++a)
        for (int b = 1; b < 4; ++b)
            quadrant += w.masked(a * a + b * b);
    for (Index i = 0; i < lat.size(); ++i) {
        if (lat.x()[i] == 0 && lat.y()[i] == 0) {
            EXPECT_NEAR(n[static_cast<std::size_t>(i)], quadrant + 2 * axis, 1e-12);
        }
    }
    const Real n0 = square_lattice_constants(w, l0).n0;
    EXPECT_NEAR(4 * quadrant + 4 * axis, n0, 1e-12);
}

TEST(NumberDensity, OfKindSkipsOtherTargets) {
    test::Lattice lat(10, 10, 1.0, 4.2);
    std::int32_t* kind = lat.store.data(IntField::Kind);
    for (Index i = 0; i < lat.size(); i += 2)
        kind[i] = kWall;
    std::vector<Real> a(static_cast<std::size_t>(lat.size())), b(a.size());
    const CubicWeight w(4.0);
    number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, a.data());
    number_density_of_kind(lat.size(), lat.x(), lat.y(), kind, kFluid, lat.cells.view(), w,
                           b.data());
    for (Index i = 0; i < lat.size(); ++i)
        EXPECT_EQ(b[static_cast<std::size_t>(i)],
                  kind[i] == kFluid ? a[static_cast<std::size_t>(i)] : 0.0);
}

namespace {
/// d/dt of the summation n_i(r + t u) at t = 0 by a central difference with step 1e-6 s (the
/// cell list stays valid: displacements of about 1e-6 m).
std::vector<Real> central_difference_rate(const test::Lattice& lat, const std::vector<Real>& u,
                                          const std::vector<Real>& v, const CubicWeight& w) {
    const Real h = 1e-6;
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    std::vector<Real> xp(sz), yp(sz), xm(sz), ym(sz), np(sz), nm(sz), rate(sz);
    for (Index i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        xp[k] = lat.x()[i] + h * u[k];
        yp[k] = lat.y()[i] + h * v[k];
        xm[k] = lat.x()[i] - h * u[k];
        ym[k] = lat.y()[i] - h * v[k];
    }
    number_density(n, xp.data(), yp.data(), lat.cells.view(), w, np.data());
    number_density(n, xm.data(), ym.data(), lat.cells.view(), w, nm.data());
    for (std::size_t k = 0; k < sz; ++k)
        rate[k] = (np[k] - nm[k]) / (2 * h);
    return rate;
}

/// A disordered cloud (jitter 0.3 l0, l0 = 0.01 m) whose lowest 4 l0 are walls at rest, the
/// fluid moving with a smooth velocity field.
struct MovingCloud {
    test::Lattice lat{16, 16, 0.01, 4.2 * 0.01, 0.3, 5};
    std::vector<Real> u, v;
    MovingCloud() {
        lat.set_bottom_layers(-std::numeric_limits<Real>::infinity(), 4 * 0.01);
        const std::int32_t* kind = lat.store.data(IntField::Kind);
        u.resize(static_cast<std::size_t>(lat.size()));
        v.resize(u.size());
        for (Index i = 0; i < lat.size(); ++i) {
            const Real x = lat.x()[i], y = lat.y()[i];
            const bool wall = kind[i] != kFluid;
            u[static_cast<std::size_t>(i)] = wall ? 0 : std::sin(40 * x) + 3 * y;
            v[static_cast<std::size_t>(i)] = wall ? 0 : std::cos(30 * y) - 2 * x * x;
        }
    }
};
}  // namespace

TEST(NumberDensityMoments, KernelRateIsTheTimeDerivativeOfTheSummation) {
    // A disordered cloud (jitter 0.3 l0), a quarter of it walls at rest, and a random smooth
    // velocity field: the kernel rate sum w'(r) (r_j - r_i).(u_j - u_i) / r must be
    // d/dt of the summation n_i(r + t u) at t = 0 (central difference, step 1e-6 s).
    const Real l0 = 0.01;
    MovingCloud cloud;
    const test::Lattice& lat = cloud.lat;
    const std::vector<Real>& u = cloud.u;
    const std::vector<Real>& v = cloud.v;
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const CubicWeight w(4 * l0);
    const Real n0 = square_lattice_constants(w, l0).n0;
    std::vector<Real> nd(u.size()), gx(u.size()), gy(u.size()), m1(u.size()), m2(u.size()),
        m3(u.size()), rate(u.size());
    DensityMoments mo{gx.data(), gy.data(), m1.data(), m2.data(), m3.data(), 1 / n0};
    mo.u = u.data();
    mo.v = v.data();
    mo.rate = rate.data();
    number_density_moments(n, lat.x(), lat.y(), kind, lat.cells.view(), w, nd.data(), mo);
    const std::vector<Real> fd_rate = central_difference_rate(lat, u, v, w);
    int checked = 0;
    Real largest = 0;
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        const auto k = static_cast<std::size_t>(i);
        const Real fd = fd_rate[k];
        largest = std::max(largest, std::abs(fd));
        EXPECT_NEAR(rate[k], fd, 1e-6 * (1 + std::abs(fd))) << "particle " << i;
        ++checked;
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(largest, 10.0);  // the field does compress the cloud: the check is not 0 = 0

    // The other sums of the pass, against a plain double loop over all pairs with the masked
    // weight (the pass takes the self pair and subtracts its w(0) = 1, and forms M_yy from the
    // trace sum w - M_xx): n, grad n = -sum w'(r) (r_j - r_i) / r, and
    // M = (1/n0) sum w (r_j - r_i)(r_j - r_i)^T / r^2.
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        const auto k = static_cast<std::size_t>(i);
        Real sn = 0, sgx = 0, sgy = 0, sxx = 0, sxy = 0, syy = 0;
        for (Index j = 0; j < n; ++j) {
            const Real dx = lat.x()[j] - lat.x()[i], dy = lat.y()[j] - lat.y()[i];
            const Real r2 = dx * dx + dy * dy;
            const Real wij = w.masked(r2), g = w.masked_dw_over_r(r2);
            sn += wij;
            sgx -= g * dx;
            sgy -= g * dy;
            if (wij > 0) {
                sxx += wij * dx * dx / r2;
                sxy += wij * dx * dy / r2;
                syy += wij * dy * dy / r2;
            }
        }
        EXPECT_NEAR(nd[k], sn, 1e-12 * sn) << "particle " << i;
        EXPECT_NEAR(gx[k], sgx, 1e-9 * (1 + std::abs(sgx))) << "particle " << i;
        EXPECT_NEAR(gy[k], sgy, 1e-9 * (1 + std::abs(sgy))) << "particle " << i;
        EXPECT_NEAR(m1[k], sxx / n0, 1e-12) << "particle " << i;
        EXPECT_NEAR(m2[k], sxy / n0, 1e-12) << "particle " << i;
        EXPECT_NEAR(m3[k], syy / n0, 1e-12) << "particle " << i;
    }
}

// The pass in single precision (solver.precision = "single") against the double one on the
// same disordered cloud with walls, and the plain number density too. Float arithmetic rounds
// by 2^-24 = 6e-8 per operation and the coordinates (the cloud spans 0.16 m) by 2^-25 x 0.16 m
// = 5e-9 m, 5e-7 of l0, so sums of about 50 terms agree to a few 1e-7 of their scale. Measured
// worst differences over the scale of each quantity (n0 for n; the largest |grad n|, M_xx and
// |rate| for the others): 2.2e-7 (n), 3.1e-7 (grad n), 3.3e-7 (M), 1.6e-7 (rate), 2.4e-7 (the
// plain number density). Bound 1e-6, 3x above: a lost factor of the coordinates' precision
// fails.
TEST(NumberDensityMoments, SinglePrecisionAgreesWithDoubleToItsRoundOff) {
    const Real l0 = 0.01;
    MovingCloud cloud;
    const test::Lattice& lat = cloud.lat;
    const std::vector<Real>& u = cloud.u;
    const std::vector<Real>& v = cloud.v;
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    const CubicWeight w(4 * l0);
    const Real n0 = square_lattice_constants(w, l0).n0;
    std::array<std::vector<Real>, 2> f[7];
    for (int pr = 0; pr < 2; ++pr) {
        for (auto& a : f)
            a[pr].resize(sz);
        DensityMoments mo{f[1][pr].data(), f[2][pr].data(), f[3][pr].data(),
                          f[4][pr].data(), f[5][pr].data(), 1 / n0};
        mo.u = u.data();
        mo.v = v.data();
        mo.rate = f[6][pr].data();
        mo.precision = pr == 0 ? Precision::Double : Precision::Single;
        number_density_moments(n, lat.x(), lat.y(), kind, lat.cells.view(), w, f[0][pr].data(), mo);
    }
    // Quantities 0 n, 1-2 grad n, 3-5 M, 6 the rate, with the scale of their family.
    Real e[7] = {}, scale[7] = {};
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        const auto k = static_cast<std::size_t>(i);
        for (int q = 0; q < 7; ++q) {
            e[q] = std::max(e[q], std::abs(f[q][1][k] - f[q][0][k]));
            scale[q] = std::max(scale[q], std::abs(f[q][0][k]));
        }
    }
    const Real family[7] = {n0,
                            std::max(scale[1], scale[2]),
                            std::max(scale[1], scale[2]),
                            scale[3],
                            scale[3],
                            scale[3],
                            scale[6]};
    for (int q = 0; q < 7; ++q) {
        EXPECT_LT(e[q], 1e-6 * family[q]) << "quantity " << q;
        EXPECT_GT(e[q], 0) << "quantity " << q << ": no round-off, not the float pass";
    }
    std::vector<Real> nd_s(sz), nd_d(sz);
    number_density(n, lat.x(), lat.y(), lat.cells.view(), w, nd_d.data());
    number_density_single(n, lat.x(), lat.y(), lat.cells.view(), w, nd_s.data());
    Real en = 0;
    for (std::size_t k = 0; k < sz; ++k)
        en = std::max(en, std::abs(nd_s[k] - nd_d[k]));
    EXPECT_LT(en, 1e-6 * n0);
    EXPECT_GT(en, 0);
}

// The continuity rate sums g (r_j - r_i).(u_j - u_i): a uniform velocity U added to every
// particle changes nothing. In single precision the pass copies the velocities relative to the
// centre of their range and forms the differences from those copies. A 5 m/s, -2 m/s stream
// over a +-0.05 m/s field: the rates agree to 1e-7 of their scale (measured: exactly). Without
// the shift the float copies of u + U round by 2^-24 x 5 m/s and the rates differed by 3.4e-6
// of their scale; summing g r.u_j and adding u_i.grad n, as the double pass does, by 8.7e-6
// (the cancellation that moved a LaRocque ensemble's velocity at 0.5 s by 3.9 standard errors).
TEST(NumberDensityMoments, SinglePrecisionRateIsGalileanInvariant) {
    const Real l0 = 0.01;
    test::Lattice lat(16, 16, l0, 4.2 * l0, 0.3, 5);
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    const CubicWeight w(4 * l0);
    const Real n0 = square_lattice_constants(w, l0).n0;
    std::vector<Real> rate[2];
    for (int shifted = 0; shifted < 2; ++shifted) {
        std::vector<Real> u(sz), v(sz);
        for (Index i = 0; i < n; ++i) {
            const Real x = lat.x()[i], y = lat.y()[i];
            u[static_cast<std::size_t>(i)] = std::sin(40 * x) * 0.05 + (shifted ? 5.0 : 0.0);
            v[static_cast<std::size_t>(i)] = std::cos(30 * y) * 0.05 + (shifted ? -2.0 : 0.0);
        }
        std::vector<Real> nd(sz), gx(sz), gy(sz), m1(sz), m2(sz), m3(sz);
        rate[shifted].resize(sz);
        DensityMoments mo{gx.data(), gy.data(), m1.data(), m2.data(), m3.data(), 1 / n0};
        mo.u = u.data();
        mo.v = v.data();
        mo.rate = rate[shifted].data();
        mo.precision = Precision::Single;
        number_density_moments(n, lat.x(), lat.y(), kind, lat.cells.view(), w, nd.data(), mo);
    }
    Real e = 0, scale = 0;
    for (std::size_t k = 0; k < sz; ++k) {
        e = std::max(e, std::abs(rate[1][k] - rate[0][k]));
        scale = std::max(scale, std::abs(rate[0][k]));
    }
    ASSERT_GT(scale, 1.0);
    EXPECT_LE(e, 1e-7 * scale);
}

TEST(WallPnd, RateIsTheTimeDerivativeAndDiffusionKeepsTheHydrostaticField) {
    // Walls (a quarter of a jittered cloud, moving with a velocity field of their own, as a
    // gate does) among fluid and dummies. (a) The wall rate is d/dt of the summation (central
    // difference). (b) The diffusion sum vanishes for the hydrostatic continuity PND
    // nc = a - hydro_coef y, whatever the dummies hold (they are excluded), and not for a
    // disturbed one. Fluid entries are left alone.
    const Real l0 = 0.01;
    test::Lattice lat(14, 14, l0, 4.2 * l0, 0.25, 9);
    lat.set_bottom_layers(2 * l0, 5 * l0);
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    std::vector<Real> u(sz), v(sz);
    for (Index i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        u[k] = std::sin(50 * lat.x()[i]) + 2 * lat.y()[i];
        v[k] = 0.5 * std::cos(40 * lat.y()[i]);
    }
    const CubicWeight w(4 * l0);
    const Real hc = 0.03;  // [1/m]
    std::vector<Real> nc(sz), rate(sz, -7), diff(sz, -7), kind_real(sz);
    kinds_as_real(n, kind, kind_real.data());
    for (Index i = 0; i < n; ++i)
        nc[static_cast<std::size_t>(i)] = kind[i] == kDummy ? 99 : 4.2 - hc * lat.y()[i];
    wall_pnd_rate_and_diffusion(n, lat.x(), lat.y(), u.data(), v.data(), kind_real.data(),
                                nc.data(), lat.cells.view(), w, hc, nullptr, nullptr, rate.data(),
                                diff.data());
    const std::vector<Real> fd_rate = central_difference_rate(lat, u, v, w);
    int walls = 0;
    Real largest = 0;
    for (Index i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (kind[i] != kWall) {
            EXPECT_EQ(rate[k], -7);
            EXPECT_EQ(diff[k], -7);
            continue;
        }
        const Real fd = fd_rate[k];
        largest = std::max(largest, std::abs(fd));
        EXPECT_NEAR(rate[k], fd, 1e-6 * (1 + std::abs(fd))) << "wall " << i;
        EXPECT_NEAR(diff[k], 0, 1e-12) << "wall " << i;
        ++walls;
    }
    EXPECT_GT(walls, 30);
    EXPECT_GT(largest, 5.0);
    // A bump in one fluid particle's nc shows in the diffusion sum of the walls near it.
    Index bump = -1;
    for (Index i = 0; i < n && bump < 0; ++i)
        if (kind[i] == kFluid && lat.y()[i] < 6 * l0 && lat.x()[i] > 5 * l0) bump = i;
    ASSERT_GE(bump, 0);
    nc[static_cast<std::size_t>(bump)] += 0.1;
    wall_pnd_rate_and_diffusion(n, lat.x(), lat.y(), u.data(), v.data(), kind_real.data(),
                                nc.data(), lat.cells.view(), w, hc, nullptr, nullptr, rate.data(),
                                diff.data());
    Real most = 0;
    for (Index i = 0; i < n; ++i)
        if (kind[i] == kWall) most = std::max(most, diff[static_cast<std::size_t>(i)]);
    EXPECT_GT(most, 0.01);
}

TEST(RenormalisedGradient, ExactForLinearFieldsOnCutAndDisorderedSupports) {
    // L = M^-1 sum (f_j - f_i) r w / r^2 reproduces the gradient of a linear field exactly,
    // whatever the support: at the lattice's edges and corners (the free surface), on a
    // jittered lattice, and next to walls that are left out (max_kind = fluid). That is what
    // makes the corrected PND diffusion vanish for smooth fields (Antuono et al. 2010).
    const Real l0 = 0.01;
    test::Lattice lat(16, 16, l0, 4.2 * l0, 0.2, 11);
    lat.set_bottom_layers(2 * l0, 4 * l0);
    const std::int32_t* kind = lat.store.data(IntField::Kind);
    const Index n = lat.size();
    const auto sz = static_cast<std::size_t>(n);
    std::vector<Real> kr(sz), f(sz), gx(sz, -7), gy(sz, -7);
    kinds_as_real(n, kind, kr.data());
    const CubicWeight w(4 * l0);
    const Real n0 = square_lattice_constants(w, l0).n0;
    for (const Real max_kind : {Real(kFluid), Real(kWall)}) {
        for (Index i = 0; i < n; ++i)  // garbage outside the particles that take part
            f[static_cast<std::size_t>(i)] = kr[static_cast<std::size_t>(i)] <= max_kind
                                                 ? 4.2 + 3 * lat.x()[i] - 7 * lat.y()[i]
                                                 : 99;
        renormalised_gradient(n, lat.x(), lat.y(), kr.data(), f.data(), lat.cells.view(), w,
                              max_kind, n0, gx.data(), gy.data());
        int taken = 0;
        for (Index i = 0; i < n; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (kr[k] > max_kind) {
                EXPECT_EQ(gx[k], 0);
                EXPECT_EQ(gy[k], 0);
                continue;
            }
            EXPECT_NEAR(gx[k], 3, 1e-9) << "particle " << i << " max_kind " << max_kind;
            EXPECT_NEAR(gy[k], -7, 1e-9) << "particle " << i << " max_kind " << max_kind;
            ++taken;
        }
        EXPECT_GT(taken, 150);
    }
}

}  // namespace wcmps::kernels
