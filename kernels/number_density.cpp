// SPDX-License-Identifier: MIT
#include "kernels/number_density.hpp"

#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/detail/pnd_diffusion.hpp"
#include "kernels/weight.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace wcmps::kernels {

namespace {
template <class Weight>
inline Real density_sum(Index i, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                        const CellListView& cells, const Weight& w) {
    const Real xi = x[i], yi = y[i];
    detail::Acc acc;
    // loads: 2 Real per candidate; the self pair and r >= re give w = 0 (no branch).
    detail::for_each_candidate(
        cells, i, [&](Index j, int l) __attribute__((always_inline)) {
            const Real dx = x[j] - xi, dy = y[j] - yi;
            acc.v[l] += w.masked(dx * dx + dy * dy);
        });
    return acc.sum();
}
}  // namespace

template <class Weight>
void number_density(Index n, const Real* x, const Real* y, const CellListView& cells,
                    const Weight& w, Real* n_out) {
#pragma omp parallel for default(none) firstprivate(n, x, y, cells, w, n_out) schedule(static)
    for (Index i = 0; i < n; ++i)
        n_out[i] = density_sum(i, x, y, cells, w);
}

void number_density_single(Index n, const Real* x, const Real* y, const CellListView& cells,
                           const CubicWeight& w, Real* n_out) {
    namespace s = detail::simd;
    const detail::FloatCopies fc(x, y, n);
    const float* WCMPS_RESTRICT fx = fc.x();
    const float* WCMPS_RESTRICT fy = fc.y();
    const auto re2 = static_cast<float>(w.re2), inv_re = static_cast<float>(w.inv_re);
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel default(none) firstprivate(n, x, y, cells, w, n_out, fx, fy, re2, inv_re, bbp)
    for (auto [i, end] = detail::thread_share(cells, n); i < end; ++i) {
        const s::F vxi = s::set1(fx[i]), vyi = s::set1(fy[i]), vre2 = s::set1(re2),
                   vinv = s::set1(inv_re), one = s::set1(1.0f), z = s::zero();
        s::F nn = z;
        detail::for_each_block_pair_culled(
            cells, *bbp, i, x[i], y[i],
            w.re2, [&](auto load, s::M lanes) __attribute__((always_inline)) {
                const s::F dx = s::sub(load(fx), vxi), dy = s::sub(load(fy), vyi);
                const s::F r2 = s::fma(dy, dy, s::mul(dx, dx));
                // CubicWeight::masked: 0 < r < re (the self pair excluded), NaN weighs 0.
                const s::M in = s::lt(s::gt(lanes, r2, z), r2, vre2);
                const s::F t = s::fnma(s::sqrt(r2), vinv, one);
                nn = s::add(nn, s::keep(in, s::mul(s::mul(t, t), t)));
            });
        n_out[i] = s::sum(nn);
    }
}

template <class Weight>
void number_density_of_kind(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            std::int32_t target_kind, const CellListView& cells, const Weight& w,
                            Real* n_out) {
#pragma omp parallel for default(none) firstprivate(n, x, y, kind, target_kind, cells, w, n_out) \
    schedule(static)
    for (Index i = 0; i < n; ++i)
        n_out[i] = kind[i] == target_kind ? density_sum(i, x, y, cells, w) : Real(0);
}

namespace {
/// A wall or dummy target of the moments pass (either precision): its number density in double,
/// every other output 0.
template <bool kRate, class Weight>
inline void boundary_moments(Index i, const Real* x, const Real* y, const CellListView& cells,
                             const Weight& w, Real* n_out, const DensityMoments& out) {
    n_out[i] = density_sum(i, x, y, cells, w);
    out.gnx[i] = out.gny[i] = out.mxx[i] = out.mxy[i] = out.myy[i] = 0;
    if constexpr (kRate) out.rate[i] = 0;
}

/// What the moments pass computes besides n, grad n and M: nothing, or the kernel rate of the
/// continuity PND. A template argument so that the block loop carries only its own
/// accumulators (the pass is bound by its operation count).
enum class MomentsExtra { None, Rate };

template <MomentsExtra kExtra, class Weight>
void moments_impl(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                  const std::int32_t* WCMPS_RESTRICT kind, const CellListView& cells,
                  const Weight& w, Real* WCMPS_RESTRICT n_out, const DensityMoments& out) {
    constexpr bool kRate = kExtra == MomentsExtra::Rate;
    const Real* WCMPS_RESTRICT u = out.u;
    const Real* WCMPS_RESTRICT v = out.v;
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel default(none) firstprivate(n, x, y, kind, cells, w, n_out, out, u, v, bbp)
    for (auto [i, end] = detail::thread_share(cells, n); i < end; ++i) {
        if (kind[i] != kFluid) {
            boundary_moments<kRate>(i, x, y, cells, w, n_out, out);
            continue;
        }
        const Real xi = x[i], yi = y[i];
        const Real ui = kRate ? u[i] : Real(0);
        const Real vi = kRate ? v[i] : Real(0);
        detail::Acc nn, gx, gy, sxx, sxy, rate;
        // Blocks beyond re add exactly 0 to every sum (t = 0 there).
        detail::for_each_candidate_culled(
            cells, *bbp, i, xi, yi, w.re2, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                // The self pair is taken (terms_with_self: no compare or select per candidate)
                // and adds exactly 1 to nn, subtracted below, and exactly 0 to every other
                // sum: each carries dx or dy, or w'/r = 0.
                const auto t = w.terms_with_self(dx * dx + dy * dy);
                const Real g = t.dw_over_r;  // grad_i w = -g (r_j - r_i)
                nn.v[l] += t.w;
                gx.v[l] -= g * dx;
                gy.v[l] -= g * dy;
                const Real sx = t.w_over_r2 * dx;
                sxx.v[l] += sx * dx;
                sxy.v[l] += sx * dy;
                // sum g (r_j - r_i).(u_j - u_i) = sum g (r_j - r_i).u_j + u_i.grad n (below):
                // the u_i part reuses the grad n sums, two subtractions fewer per candidate.
                if constexpr (kRate) rate.v[l] += g * (dx * u[j] + dy * v[j]);
            });
        const Real nsum = nn.sum() - 1;  // without the self pair's w(0) = 1
        n_out[i] = nsum;
        out.gnx[i] = gx.sum();
        out.gny[i] = gy.sum();
        // M_yy from the trace: (dx^2 + dy^2) / r^2 = 1 for every pair, so sum w dy^2 / r^2 =
        // sum w - sum w dx^2 / r^2 (one accumulator and two operations per candidate fewer).
        const Real sxx_sum = sxx.sum();
        out.mxx[i] = sxx_sum * out.inv_n0;
        out.mxy[i] = sxy.sum() * out.inv_n0;
        out.myy[i] = (nsum - sxx_sum) * out.inv_n0;
        if constexpr (kRate) out.rate[i] = rate.sum() + ui * out.gnx[i] + vi * out.gny[i];
    }
}

/// One fluid target's sums of the single-precision moments pass.
struct MomentsSingleSums {
    float nn, gx, gy, sxx, sxy, rate;
};

template <MomentsExtra kExtra>
inline __attribute__((always_inline)) MomentsSingleSums moments_single_target(
    const float* WCMPS_RESTRICT fx, const float* WCMPS_RESTRICT fy, const float* WCMPS_RESTRICT fu,
    const float* WCMPS_RESTRICT fv, const CubicWeight& w, const CellListView& cells,
    detail::CulledPass& pass, Index i, Real xi, Real yi) {
    namespace s = detail::simd;
    constexpr bool kRate = kExtra == MomentsExtra::Rate;
    const s::F vxi = s::set1(fx[i]), vyi = s::set1(fy[i]), z = s::zero(), one = s::set1(1.0f);
    const s::F ui = s::set1(kRate ? fu[i] : 0.0f), vi = s::set1(kRate ? fv[i] : 0.0f);
    const s::F vinv = s::set1(static_cast<float>(w.inv_re)), vtiny = s::set1(w.tiny_r2_single()),
               m3inv = s::set1(static_cast<float>(-3 * w.inv_re));
    s::F nn = z, gx = z, gy = z, sxx = z, sxy = z, rate = z;
    detail::for_each_block_pair_culled(
        cells, pass, i, xi, yi, w.re2, [&](auto load, s::M lanes) __attribute__((always_inline)) {
            const s::F dx = s::sub(load(fx), vxi), dy = s::sub(load(fy), vyi);
            const s::F r2 = s::fma(dy, dy, s::mul(dx, dx));
            // CubicWeight::terms_with_self in float; the empty lanes weigh 0.
            const s::F r = s::sqrt(r2);
            const s::F inv_r2 = s::div(one, s::add(r2, vtiny));
            const s::F t = s::keep(lanes, s::max0(s::fnma(r, vinv, one)));  // NaN kept
            const s::F t2 = s::mul(t, t);
            const s::F wr = s::mul(t2, t);
            const s::F g = s::mul(s::mul(m3inv, t2), s::mul(r, inv_r2));
            nn = s::add(nn, wr);
            gx = s::fnma(g, dx, gx);
            gy = s::fnma(g, dy, gy);
            const s::F sx = s::mul(s::mul(wr, inv_r2), dx);
            sxx = s::fma(sx, dx, sxx);
            sxy = s::fma(sx, dy, sxy);
            // The rate from the velocity differences (the copies relative to the centre of their
            // range): the double pass's split into sum g r.u_j and u_i.grad n cancels
            // |u| / |u_j - u_i| digits (a 3 m/s front against 0.05 m/s differences: 60), which
            // float does not have (tests/kernels/number_density_test.cpp, Galilean invariance).
            if constexpr (kRate) {
                const s::F du = s::sub(load(fu), ui), dv = s::sub(load(fv), vi);
                rate = s::fma(g, s::fma(dx, du, s::mul(dy, dv)), rate);
            }
        });
    float o[8];
    s::sums8({nn, gx, gy, sxx, sxy, rate, z, z}, o);
    return {o[0], o[1], o[2], o[3], o[4], o[5]};
}

/// moments_impl in single precision for the fluid targets (DensityMoments::precision), from
/// float copies of x, y (and u, v for the rate); the others' n as in double.
template <MomentsExtra kExtra>
void moments_single(Index n, const Real* x, const Real* y, const std::int32_t* WCMPS_RESTRICT kind,
                    const CellListView& cells, const CubicWeight& w, Real* WCMPS_RESTRICT n_out,
                    const DensityMoments& out) {
    constexpr bool kRate = kExtra == MomentsExtra::Rate;
    using Shift = detail::FloatCopies::Shift;
    const detail::FloatCopies fc(
        x, y, n,
        {{kRate ? out.u : nullptr, Shift::Centre}, {kRate ? out.v : nullptr, Shift::Centre}});
    const float* fx = fc.x();
    const float* fy = fc.y();
    const float* fu = fc.field(0);
    const float* fv = fc.field(1);
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel default(none) \
    firstprivate(n, x, y, kind, cells, w, n_out, out, fx, fy, fu, fv, bbp)
    for (auto [i, end] = detail::thread_share(cells, n); i < end; ++i) {
        if (kind[i] != kFluid) {
            boundary_moments<kRate>(i, x, y, cells, w, n_out, out);
            continue;
        }
        const MomentsSingleSums r =
            moments_single_target<kExtra>(fx, fy, fu, fv, w, cells, *bbp, i, x[i], y[i]);
        const Real nsum = Real(r.nn) - 1;  // without the self pair's w(0) = 1
        n_out[i] = nsum;
        out.gnx[i] = r.gx;
        out.gny[i] = r.gy;
        out.mxx[i] = Real(r.sxx) * out.inv_n0;
        out.mxy[i] = Real(r.sxy) * out.inv_n0;
        out.myy[i] = (nsum - Real(r.sxx)) * out.inv_n0;
        if constexpr (kRate) out.rate[i] = r.rate;
    }
}
}  // namespace

template <class Weight>
void number_density_moments(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            const CellListView& cells, const Weight& w, Real* n_out,
                            const DensityMoments& out) {
    if (out.precision == Precision::Single) {
        if constexpr (std::is_same_v<Weight, CubicWeight>) {
            if (!out.rate)
                moments_single<MomentsExtra::None>(n, x, y, kind, cells, w, n_out, out);
            else
                moments_single<MomentsExtra::Rate>(n, x, y, kind, cells, w, n_out, out);
            return;
        } else {
            throw std::invalid_argument(
                "number_density_moments: single precision takes the cubic weight of WC-MPS only");
        }
    }
    if (!out.rate)
        moments_impl<MomentsExtra::None>(n, x, y, kind, cells, w, n_out, out);
    else
        moments_impl<MomentsExtra::Rate>(n, x, y, kind, cells, w, n_out, out);
}

namespace {
template <bool kCorrected, class Weight>
void wall_pnd_impl(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                   const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                   const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT nc,
                   const CellListView& cells, const Weight& w, Real hydro_coef,
                   const Real* WCMPS_RESTRICT lgx, const Real* WCMPS_RESTRICT lgy,
                   Real* WCMPS_RESTRICT rate, Real* WCMPS_RESTRICT diff) {
    // The plain loop: culling blocks (for_each_candidate_culled) would build the boxes of
    // every particle for the few wall targets.
#pragma omp parallel for default(none) firstprivate(n, x, y, u, v, kind, nc, cells, w, hydro_coef, \
                                                    lgx, lgy, rate, diff) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kWall) continue;
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i], nci = nc[i];
        const Real lxi = kCorrected ? lgx[i] : Real(0), lyi = kCorrected ? lgy[i] : Real(0);
        detail::Acc rt, df;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                const Real g = w.masked_dw_over_r(r2);
                rt.v[l] += g * (dx * (u[j] - ui) + dy * (v[j] - vi));
                const Real kj = kind[j];
                const Real wij = kj != Real(kDummy) ? w.masked(r2) : Real(0);
                // The pair term of the fluid's sum with the opposite sign (VelocityDerivatives).
                // The form is a template argument, not a test per candidate: that kept the loop
                // from vectorising and doubled the density phase of a Zhou run.
                df.v[l] += wij * detail::pnd_pair_term<kCorrected>(nc, lgx, lgy, j, nci, lxi, lyi,
                                                                   dx, dy, hydro_coef);
            });
        rate[i] = rt.sum();
        diff[i] = df.sum();
    }
}
}  // namespace

template <class Weight>
void wall_pnd_rate_and_diffusion(Index n, const Real* x, const Real* y, const Real* u,
                                 const Real* v, const Real* kind, const Real* nc,
                                 const CellListView& cells, const Weight& w, Real hydro_coef,
                                 const Real* lgx, const Real* lgy, Real* rate, Real* diff) {
    if (lgx && lgy)
        wall_pnd_impl<true>(n, x, y, u, v, kind, nc, cells, w, hydro_coef, lgx, lgy, rate, diff);
    else
        wall_pnd_impl<false>(n, x, y, u, v, kind, nc, cells, w, hydro_coef, lgx, lgy, rate, diff);
}

template <class Weight>
void renormalised_gradient(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                           const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT f,
                           const CellListView& cells, const Weight& w, Real max_kind, Real n0,
                           Real* WCMPS_RESTRICT gx, Real* WCMPS_RESTRICT gy) {
    const Real tiny = w.tiny_r2(), inv_n0 = 1 / n0;
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, kind, f, cells, w, max_kind, inv_n0, gx, gy, tiny, bbp) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] > max_kind) {
            gx[i] = gy[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], fi = f[i];
        detail::Acc sx, sy, mxx, mxy, myy;
        detail::for_each_candidate_culled(
            cells, *bbp, i, xi, yi, w.re2, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                // self pair kept: every term carries dx or dy (weight.hpp, masked_with_self)
                const Real s =
                    (kind[j] <= max_kind ? w.masked_with_self(r2) : Real(0)) / (r2 + tiny);
                const Real df = (f[j] - fi) * s;
                sx.v[l] += df * dx;
                sy.v[l] += df * dy;
                mxx.v[l] += s * dx * dx;
                mxy.v[l] += s * dx * dy;
                myy.v[l] += s * dy * dy;
            });
        const Real a = mxx.sum() * inv_n0, b = mxy.sum() * inv_n0, c = myy.sum() * inv_n0;
        const Real bx = sx.sum() * inv_n0, by = sy.sum() * inv_n0;
        // Invert M where it is well conditioned (a corner's quarter support still is: M/n0 ~
        // I/8 there); a few nearly collinear neighbours (spray) take the plain gradient.
        const Real det = a * c - b * b, half_trace = Real(0.5) * (a + c);
        if (half_trace > Real(0.025) && det > Real(0.05) * half_trace * half_trace) {
            gx[i] = (c * bx - b * by) / det;
            gy[i] = (a * by - b * bx) / det;
        } else {
            gx[i] = 2 * bx;  // d = 2: the plain MPS gradient, exact on a full lattice support
            gy[i] = 2 * by;
        }
    }
}

template void renormalised_gradient<CubicWeight>(Index, const Real*, const Real*, const Real*,
                                                 const Real*, const CellListView&,
                                                 const CubicWeight&, Real, Real, Real*, Real*);
template void renormalised_gradient<KoshizukaWeight>(Index, const Real*, const Real*, const Real*,
                                                     const Real*, const CellListView&,
                                                     const KoshizukaWeight&, Real, Real, Real*,
                                                     Real*);

template void wall_pnd_rate_and_diffusion<CubicWeight>(Index, const Real*, const Real*, const Real*,
                                                       const Real*, const Real*, const Real*,
                                                       const CellListView&, const CubicWeight&,
                                                       Real, const Real*, const Real*, Real*,
                                                       Real*);

template void number_density_moments<CubicWeight>(Index, const Real*, const Real*,
                                                  const std::int32_t*, const CellListView&,
                                                  const CubicWeight&, Real*, const DensityMoments&);

template void number_density<CubicWeight>(Index, const Real*, const Real*, const CellListView&,
                                          const CubicWeight&, Real*);
template void number_density<KoshizukaWeight>(Index, const Real*, const Real*, const CellListView&,
                                              const KoshizukaWeight&, Real*);
template void number_density_of_kind<CubicWeight>(Index, const Real*, const Real*,
                                                  const std::int32_t*, std::int32_t,
                                                  const CellListView&, const CubicWeight&, Real*);
template void number_density_of_kind<KoshizukaWeight>(Index, const Real*, const Real*,
                                                      const std::int32_t*, std::int32_t,
                                                      const CellListView&, const KoshizukaWeight&,
                                                      Real*);

}  // namespace wcmps::kernels
