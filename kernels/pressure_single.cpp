// SPDX-License-Identifier: MIT
// The pressure gradient in single precision: pressure.cpp's gradient_impl with float pair
// arithmetic over 16 lanes (kernels/detail/simd16.hpp).
#include "kernels/detail/gradient_single.hpp"
#include "kernels/detail/neighbor_blocks.hpp"

#include <limits>

namespace wcmps::kernels::detail {

namespace {
/// The float copies and constants of a single-precision gradient pass.
struct GradientSingleInputs {
    const float *x, *y, *p, *h, *q, *n;  ///< h: Cmps's p-hat; q, n: PndWeighted's p/n and n
    float re2, inv_re, tiny, min_re2, near2;
};
/// One target's sums of the single-precision gradient: sum P_ij e_ij r_ij, sum e_ij r_ij (the
/// forms with the fused minimum), that minimum, and whether a pair is closer than `near`.
struct GradientSingleSums {
    Real ax, ay, bx, by, m;
    bool close;
};

template <GradientForm F, bool kFlag>
inline __attribute__((always_inline)) GradientSingleSums gradient_single_target(
    const GradientSingleInputs& in, const CellListView& cells, CulledPass& pass, Index i, Real xi,
    Real yi, Real reach2) {
    namespace v = simd;
    constexpr bool kFusedMin = (F == GradientForm::MinI || F == GradientForm::CmpsI);
    const v::F vxi = v::set1(in.x[i]), vyi = v::set1(in.y[i]), pi = v::set1(in.p[i]);
    const v::F hi = v::set1(F == GradientForm::Cmps ? in.h[i] : 0.0f);
    const v::F ni = v::set1(F == GradientForm::PndWeighted ? in.n[i] : 0.0f);
    const v::F qi = v::set1(F == GradientForm::PndWeighted ? in.q[i] : 0.0f);
    const v::F one = v::set1(1.0f), vre2 = v::set1(in.re2), vinv = v::set1(in.inv_re),
               vtiny = v::set1(in.tiny), vmin_re2 = v::set1(in.min_re2), vnear2 = v::set1(in.near2),
               vzero = v::zero(), vinf = v::set1(std::numeric_limits<float>::infinity());
    v::F sx = vzero, sy = vzero, tx = vzero, ty = vzero, mn = pi;
    v::M close = 0;
    for_each_block_pair_culled(
        cells, pass, i, xi, yi, reach2, [&](auto load, v::M lanes) __attribute__((always_inline)) {
            const v::F dx = v::sub(load(in.x), vxi), dy = v::sub(load(in.y), vyi);
            const v::F pj = load(in.p);
            const v::F r2 = v::fma(dy, dy, v::mul(dx, dx));
            // w / (r2 + tiny) with the self pair kept, as masked_with_self: every sum
            // multiplies it by dx or dy, which are 0 there.
            const v::M inr = v::lt(lanes, r2, vre2);
            const v::F t = v::fnma(v::sqrt(r2), vinv, one);
            const v::F e = v::div(v::keep(inr, v::mul(v::mul(t, t), t)), v::add(r2, vtiny));
            v::F pair;
            if constexpr (F == GradientForm::Plain)
                pair = v::sub(pj, pi);
            else if constexpr (F == GradientForm::MinI)
                pair = pj;
            else if constexpr (F == GradientForm::Symmetric || F == GradientForm::CmpsI)
                pair = v::add(pi, pj);
            else if constexpr (F == GradientForm::Cmps)
                pair = v::sub(v::add(pi, pj), v::add(hi, load(in.h)));
            else
                pair = v::fma(ni, load(in.q), v::mul(load(in.n), qi));
            const v::F pe = v::mul(pair, e);
            sx = v::fma(pe, dx, sx);
            sy = v::fma(pe, dy, sy);
            if constexpr (kFusedMin) {
                tx = v::fma(e, dx, tx);
                ty = v::fma(e, dy, ty);
                mn = v::min(mn, v::blend(v::lt(lanes, r2, vmin_re2), pj, vinf));
            }
            if constexpr (kFlag)
                close = static_cast<v::M>(close | v::lt(v::gt(lanes, r2, vzero), r2, vnear2));
        });
    float o[8];
    v::sums8({sx, sy, tx, ty, vzero, vzero, vzero, vzero}, o);
    return {o[0], o[1], o[2], o[3], v::min_of(mn), close != 0};
}

/// gradient_impl in single precision (GradientExtras::precision): the same sums over the same
/// kept blocks, two blocks per 16-lane vector, from float copies of x, y, p (and of p-hat, p/n
/// and n for the forms that read them). The per-lane sums are reduced in float, then the
/// target's results taken to double. The collision flag and the minimum test r2 as the double
/// pass does, on the float r2.
template <GradientForm F, bool kFlag>
void gradient_single(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                     const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT h_in,
                     const Real* WCMPS_RESTRICT nd, const std::int32_t* WCMPS_RESTRICT kind,
                     const CellListView& cells, const CubicWeight& w, Real coef,
                     const GradientExtras& ex, Real* WCMPS_RESTRICT gx, Real* WCMPS_RESTRICT gy) {
    constexpr bool kFusedMin = (F == GradientForm::MinI || F == GradientForm::CmpsI);
    Real* WCMPS_RESTRICT h_out = ex.p_min_out;
    std::int32_t* WCMPS_RESTRICT near_flag = ex.near_flag;
    if constexpr (F == GradientForm::PndWeighted) pressure_over_density(n, p, nd, ex.p_over_n);
    constexpr bool kCmps = F == GradientForm::Cmps, kPnd = F == GradientForm::PndWeighted;
    const FloatCopies fc(
        x, y, n,
        {{p}, {kCmps ? h_in : nullptr}, {kPnd ? ex.p_over_n : nullptr}, {kPnd ? nd : nullptr}});
    const GradientSingleInputs in{fc.x(),
                                  fc.y(),
                                  fc.field(0),
                                  fc.field(1),
                                  fc.field(2),
                                  fc.field(3),
                                  static_cast<float>(w.re2),
                                  static_cast<float>(w.inv_re),
                                  w.tiny_r2_single(),
                                  static_cast<float>(w.re2 * (1 - 1e-6)),  // r = re, round-off
                                  static_cast<float>(ex.near * ex.near)};
    CulledPass pass(x, y, n);
    CulledPass* bbp = &pass;
#pragma omp parallel default(none) \
    firstprivate(n, x, y, p, h_in, kind, cells, w, coef, gx, gy, h_out, near_flag, in, bbp)
    for (auto [i, end] = thread_share(cells, n); i < end; ++i) {
        if (kind[i] != kFluid) {
            gx[i] = 0;
            gy[i] = 0;
            if (h_out) h_out[i] = p[i];
            if constexpr (kFlag) near_flag[i] = 0;
            continue;
        }
        const GradientSingleSums r =
            gradient_single_target<F, kFlag>(in, cells, *bbp, i, x[i], y[i], w.re2);
        Real ax = r.ax, ay = r.ay;
        if constexpr (F == GradientForm::MinI) {
            ax -= r.m * r.bx;
            ay -= r.m * r.by;
        } else if constexpr (F == GradientForm::CmpsI) {
            ax -= 2 * r.m * r.bx;
            ay -= 2 * r.m * r.by;
        }
        gx[i] = coef * ax;
        gy[i] = coef * ay;
        if (h_out) h_out[i] = kFusedMin ? r.m : (kCmps ? h_in[i] : p[i]);
        if constexpr (kFlag) near_flag[i] = r.close ? 1 : 0;
    }
}
}  // namespace

void pressure_gradient_single(GradientForm form, Index n, const Real* x, const Real* y,
                              const Real* p, const Real* p_min, const Real* nd,
                              const std::int32_t* kind, const CellListView& cells,
                              const CubicWeight& w, Real coef, Real* gx, Real* gy,
                              const GradientExtras& ex) {
    with_gradient_form(form, ex.near_flag != nullptr, [&]<GradientForm F, bool kFlag>() {
        gradient_single<F, kFlag>(n, x, y, p, p_min, nd, kind, cells, w, coef, ex, gx, gy);
    });
}

}  // namespace wcmps::kernels::detail
