// SPDX-License-Identifier: MIT
// Every kernel is in gather form: the result must be bitwise identical for 1 and 2 threads.
#include "kernels/collision.hpp"
#include "kernels/kinds.hpp"
#include "kernels/number_density.hpp"
#include "kernels/pressure.hpp"
#include "kernels/viscous.hpp"
#include "kernels/weight.hpp"
#include "tests/support/lattice.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <functional>
#include <vector>

namespace wcmps::kernels {

namespace {
/// Run `f` with 1 and with 2 threads and return both outputs.
std::pair<std::vector<Real>, std::vector<Real>> both(const std::function<std::vector<Real>()>& f) {
    const int nt = omp_get_max_threads();
    omp_set_num_threads(1);
    auto a = f();
    omp_set_num_threads(2);
    auto b = f();
    omp_set_num_threads(nt);
    return {a, b};
}

struct Scene {
    test::Lattice lat{60, 40, 0.01, 4.2 * 0.01, 0.3};  // jittered: no symmetric cancellation
    CubicWeight w{0.04};
    std::vector<Real> u, v, p, pmin, nd;
    Scene() {
        std::int32_t* kind = lat.store.data(IntField::Kind);
        for (Index i = 0; i < lat.size(); ++i)
            if (lat.y()[i] < 0.02) {
                kind[i] = lat.y()[i] < 0.01 ? kDummy : kWall;
                lat.store.data(RealField::WallNy)[i] = kind[i] == kWall ? -1.0 : 0.0;
            }
        u = lat.sample([](Real x, Real y) { return std::sin(40 * x) * y; });
        v = lat.sample([](Real x, Real y) { return std::cos(30 * y) * x; });
        p = lat.sample([](Real x, Real y) { return 1000 * (0.4 - y) + 50 * std::sin(90 * x); });
        pmin.resize(p.size());
        nd.resize(p.size());
        neighbour_min(lat.size(), lat.x(), lat.y(), p.data(), lat.cells.view(), w.re, pmin.data());
        number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, nd.data());
    }
    std::size_t n() const { return static_cast<std::size_t>(lat.size()); }
};

void expect_bitwise_equal(const std::vector<Real>& a, const std::vector<Real>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(a[i], b[i]) << "index " << i;
}
}  // namespace

TEST(Threading, NumberDensity) {
    Scene s;
    auto [a, b] = both([&] {
        std::vector<Real> n(s.n());
        number_density(s.lat.size(), s.lat.x(), s.lat.y(), s.lat.cells.view(), s.w, n.data());
        return n;
    });
    expect_bitwise_equal(a, b);
}

TEST(Threading, PressureGradientEveryFormInBothPrecisions) {
    Scene s;
    for (const Precision pr : {Precision::Double, Precision::Single})
        for (const GradientForm f :
             {GradientForm::Plain, GradientForm::MinI, GradientForm::Symmetric, GradientForm::Cmps,
              GradientForm::CmpsI, GradientForm::PndWeighted}) {
            auto [a, b] = both([&] {
                std::vector<Real> gx(s.n()), gy(s.n()), scratch(s.n());
                std::vector<std::int32_t> flag(s.n());
                GradientExtras ex;
                ex.p_over_n = scratch.data();
                ex.precision = pr;
                ex.near_flag = flag.data();
                ex.near = 0.006;
                pressure_gradient(f, s.lat.size(), s.lat.x(), s.lat.y(), s.p.data(), s.pmin.data(),
                                  s.nd.data(), s.lat.store.data(IntField::Kind), s.lat.cells.view(),
                                  s.w, 0.5, gx.data(), gy.data(), ex);
                gx.insert(gx.end(), gy.begin(), gy.end());
                gx.insert(gx.end(), flag.begin(), flag.end());
                return gx;
            });
            expect_bitwise_equal(a, b);
        }
}

TEST(Threading, VelocityDerivativesAndSpsInBothPrecisions) {
    Scene s;
    for (const Precision pr : {Precision::Double, Precision::Single}) {
        auto [a, b] = both([&] {
            std::vector<Real> o(7 * s.n());
            Real* q = o.data();
            const std::size_t n = s.n();
            VelocityDerivatives out{q, q + n, q + 2 * n, q + 3 * n, q + 4 * n};
            std::vector<Real> kind_real(n);
            kinds_as_real(s.lat.size(), s.lat.store.data(IntField::Kind), kind_real.data());
            out.nut = s.p.data();
            out.kind_real = kind_real.data();
            out.gx_nut = q + 5 * n;
            out.gy_nut = q + 6 * n;
            out.precision = pr;
            velocity_derivatives(s.lat.size(), s.lat.x(), s.lat.y(), s.u.data(), s.v.data(),
                                 s.lat.store.data(IntField::Kind), s.lat.cells.view(), s.w, 3.0,
                                 0.5, out);
            std::vector<Real> nut(n), gx(n), gy(n);
            sps_eddy_viscosity(s.lat.size(), s.lat.store.data(IntField::Kind), q + 2 * n, q + 3 * n,
                               q + 4 * n, 0.15, 0.01, nut.data());
            scalar_gradient(s.lat.size(), s.lat.x(), s.lat.y(), nut.data(),
                            s.lat.store.data(IntField::Kind), s.lat.cells.view(), s.w, 0.5,
                            gx.data(), gy.data());
            o.insert(o.end(), nut.begin(), nut.end());
            o.insert(o.end(), gx.begin(), gx.end());
            return o;
        });
        expect_bitwise_equal(a, b);
    }
}

// The heavy passes take each thread's targets from the cell list's cost-balanced shares
// (CellListView::share_begin) when the team size matches: any split must give the same bits.
TEST(Threading, HeavyPassesGiveTheSameBitsForAnySplitOfTheTargetsInBothPrecisions) {
    Scene s;
    const Index n = s.lat.size();
    std::vector<Real> kind_real(s.n());
    kinds_as_real(n, s.lat.store.data(IntField::Kind), kind_real.data());
    Precision pr = Precision::Double;
    const auto run = [&](const CellListView& view) {
        std::vector<Real> o(17 * s.n());
        Real* q = o.data();
        const std::size_t m = s.n();
        DensityMoments mo{q, q + m, q + 2 * m, q + 3 * m, q + 4 * m, 1 / 6.0};
        mo.u = s.u.data();
        mo.v = s.v.data();
        mo.rate = q + 5 * m;
        mo.precision = pr;
        number_density_moments(n, s.lat.x(), s.lat.y(), s.lat.store.data(IntField::Kind), view, s.w,
                               q + 6 * m, mo);
        VelocityDerivatives vd{q + 7 * m, q + 8 * m, q + 9 * m, q + 10 * m, q + 11 * m};
        vd.nut = s.p.data();
        vd.kind_real = kind_real.data();
        vd.gx_nut = q + 12 * m;
        vd.gy_nut = q + 13 * m;
        vd.precision = pr;
        velocity_derivatives(n, s.lat.x(), s.lat.y(), s.u.data(), s.v.data(),
                             s.lat.store.data(IntField::Kind), view, s.w, 3.0, 0.5, vd);
        GradientExtras ex;
        std::vector<Real> scratch(m);
        ex.p_over_n = scratch.data();
        ex.precision = pr;
        pressure_gradient(GradientForm::Symmetric, n, s.lat.x(), s.lat.y(), s.p.data(),
                          s.pmin.data(), s.nd.data(), s.lat.store.data(IntField::Kind), view, s.w,
                          0.5, q + 14 * m, q + 15 * m, ex);
        if (pr == Precision::Single)
            number_density_single(n, s.lat.x(), s.lat.y(), view, s.w, q + 16 * m);
        else
            number_density(n, s.lat.x(), s.lat.y(), view, s.w, q + 16 * m);
        return o;
    };
    const int nt = omp_get_max_threads();
    for (const Precision p : {Precision::Double, Precision::Single}) {
        pr = p;
        omp_set_num_threads(1);
        const std::vector<Real> serial = run(s.lat.cells.view());
        omp_set_num_threads(2);
        // Even (no shares), lopsided, and one thread with nothing to do.
        for (const Index cut : {Index(-1), Index(8), n / 8 * 8 - 8, Index(0)}) {
            CellListView view = s.lat.cells.view();
            const Index split[3] = {0, cut, n};
            if (cut >= 0) {
                view.share_begin = split;
                view.shares = 2;
            }
            expect_bitwise_equal(serial, run(view));
        }
    }
    omp_set_num_threads(nt);
}

TEST(Threading, Collision) {
    Scene s;
    auto [a, b] = both([&] {
        std::vector<Real> du(s.n()), dv(s.n()), kr(s.n());
        kinds_as_real(s.lat.size(), s.lat.store.data(IntField::Kind), kr.data());
        collision(s.lat.size(), s.lat.x(), s.lat.y(), s.u.data(), s.v.data(), kr.data(),
                  s.lat.store.data(RealField::WallNx), s.lat.store.data(RealField::WallNy),
                  s.lat.cells.view(), 0.008, 0.2, du.data(), dv.data());
        du.insert(du.end(), dv.begin(), dv.end());
        return du;
    });
    expect_bitwise_equal(a, b);
}

}  // namespace wcmps::kernels
