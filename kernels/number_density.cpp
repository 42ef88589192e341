// SPDX-License-Identifier: MIT
#include "kernels/number_density.hpp"

#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/weight.hpp"

#include <algorithm>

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
template <bool kDiv, class Weight>
void moments_impl(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                  const std::int32_t* WCMPS_RESTRICT kind, const CellListView& cells,
                  const Weight& w, Real* WCMPS_RESTRICT n_out, const DensityMoments& out) {
    const Real* WCMPS_RESTRICT u = out.u;
    const Real* WCMPS_RESTRICT v = out.v;
#pragma omp parallel for default(none) firstprivate(n, x, y, kind, cells, w, n_out, out, u, v) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            n_out[i] = density_sum(i, x, y, cells, w);
            out.gnx[i] = out.gny[i] = out.mxx[i] = out.mxy[i] = out.myy[i] = 0;
            if constexpr (kDiv) out.div[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i];
        const Real ui = kDiv ? u[i] : Real(0), vi = kDiv ? v[i] : Real(0);
        detail::Acc nn, gx, gy, sxx, sxy, syy, gux, guy, gvx, gvy, rate;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                const bool in = (r2 > Real(0)) & (r2 < w.re2);
                const Real wij = w.masked(r2);
                const Real g = w.masked_dw_over_r(r2);  // grad_i w = -g (r_j - r_i)
                nn.v[l] += wij;
                gx.v[l] -= g * dx;
                gy.v[l] -= g * dy;
                const Real s = wij / (in ? r2 : w.re2);
                sxx.v[l] += s * dx * dx;
                sxy.v[l] += s * dx * dy;
                syy.v[l] += s * dy * dy;
                if constexpr (kDiv) {
                    const Real du = (u[j] - ui) * s, dvv = (v[j] - vi) * s;
                    gux.v[l] += du * dx;
                    guy.v[l] += du * dy;
                    gvx.v[l] += dvv * dx;
                    gvy.v[l] += dvv * dy;
                    rate.v[l] += g * (dx * (u[j] - ui) + dy * (v[j] - vi));
                }
            });
        n_out[i] = nn.sum();
        out.gnx[i] = gx.sum();
        out.gny[i] = gy.sum();
        out.mxx[i] = sxx.sum() * out.inv_n0;
        out.mxy[i] = sxy.sum() * out.inv_n0;
        out.myy[i] = syy.sum() * out.inv_n0;
        // Corrected divergence: tr(G M^-1) with G = (1/n0) sum (u_j - u_i) (r_j - r_i)^T w / r^2,
        // exact for a linear velocity field also where the support is cut (near the free
        // surface and walls); the plain (d/n0) tr G where M is near singular.
        if constexpr (kDiv) {
            if (out.pnd_rate) {
                out.div[i] = rate.sum();
                continue;
            }
            const Real a = out.mxx[i], b = out.mxy[i], c = out.myy[i];
            const Real det = a * c - b * b;
            const Real g11 = gux.sum() * out.inv_n0, g12 = guy.sum() * out.inv_n0;
            const Real g21 = gvx.sum() * out.inv_n0, g22 = gvy.sum() * out.inv_n0;
            out.div[i] = det > Real(0.02) ? (g11 * c - g12 * b - g21 * b + g22 * a) / det
                                          : out.grad_coef / out.inv_n0 * (g11 + g22);
        }
    }
}
}  // namespace

template <class Weight>
void number_density_moments(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            const CellListView& cells, const Weight& w, Real* n_out,
                            const DensityMoments& out) {
    if (out.div)
        moments_impl<true>(n, x, y, kind, cells, w, n_out, out);
    else
        moments_impl<false>(n, x, y, kind, cells, w, n_out, out);
}

template <class Weight>
void wall_pnd_rate_and_diffusion(Index n, const Real* WCMPS_RESTRICT x,
                                 const Real* WCMPS_RESTRICT y, const Real* WCMPS_RESTRICT u,
                                 const Real* WCMPS_RESTRICT v,
                                 const std::int32_t* WCMPS_RESTRICT kind,
                                 const Real* WCMPS_RESTRICT nc, const CellListView& cells,
                                 const Weight& w, Real hydro_coef, Real* WCMPS_RESTRICT rate,
                                 Real* WCMPS_RESTRICT diff) {
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, u, v, kind, nc, cells, w, hydro_coef, rate, diff) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kWall) continue;
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i], nci = nc[i];
        detail::Acc rt, df;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                const Real g = w.masked_dw_over_r(r2);
                rt.v[l] += g * (dx * (u[j] - ui) + dy * (v[j] - vi));
                const Real kj = static_cast<Real>(kind[j]);  // a double mask: see collision.cpp
                const Real wij = kj != Real(kDummy) ? w.masked(r2) : Real(0);
                df.v[l] += wij * (nc[j] - nci + hydro_coef * dy);
            });
        rate[i] = rt.sum();
        diff[i] = df.sum();
    }
}

template void wall_pnd_rate_and_diffusion<CubicWeight>(Index, const Real*, const Real*, const Real*,
                                                       const Real*, const std::int32_t*,
                                                       const Real*, const CellListView&,
                                                       const CubicWeight&, Real, Real*, Real*);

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
