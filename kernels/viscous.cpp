// SPDX-License-Identifier: MIT
#include "kernels/viscous.hpp"

#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/detail/pnd_diffusion.hpp"
#include "kernels/weight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace wcmps::kernels {

namespace {
/// A boundary target: every output 0.
template <bool kWithNut, bool kWithDiff, bool kWithAv>
inline __attribute__((always_inline)) void zero_outputs(const VelocityDerivatives& out, Index i) {
    out.lap_u[i] = out.lap_v[i] = 0;
    out.dudx[i] = out.shear[i] = out.dvdy[i] = 0;
    if constexpr (kWithNut) out.gx_nut[i] = out.gy_nut[i] = 0;
    if constexpr (kWithDiff) out.diffusion[i] = 0;
    if constexpr (kWithAv) out.av_x[i] = out.av_y[i] = 0;
}

/// The optional outputs of a fluid target from its per-lane sums.
template <bool kWithNut, bool kWithDiff, bool kWithAv>
inline __attribute__((always_inline)) void store_optional(
    const VelocityDerivatives& out, Index i, Real grad_coef, const detail::Acc& nx,
    const detail::Acc& ny, const detail::Acc& df, const detail::Acc& ax, const detail::Acc& ay) {
    if constexpr (kWithNut) {
        out.gx_nut[i] = grad_coef * nx.sum();
        out.gy_nut[i] = grad_coef * ny.sum();
    }
    if constexpr (kWithDiff) out.diffusion[i] = df.sum();
    if constexpr (kWithAv) {
        out.av_x[i] = ax.sum();
        out.av_y[i] = ay.sum();
    }
}

/// The pass of velocity_derivatives. The self pair is not masked out: every term carries du, dv,
/// dn or (dx, dy), which are exactly 0 for j = i, and s = w / (r^2 + tiny) stays finite
/// (weight.hpp). A coincident neighbour (r = 0, du != 0) also adds exactly 0: s is finite and
/// every product with it also has dx or dy.
template <bool kWithNut, int kDiff, bool kWithAv, class Weight>
void velocity_derivatives_impl(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                               const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                               const std::int32_t* WCMPS_RESTRICT kind, const CellListView& cells,
                               const Weight& w, Real lap_coef, Real grad_coef,
                               const VelocityDerivatives& out) {
    // kDiff: 0 no diffusion sum, 1 hydrostatic-corrected, 2 corrected by the renormalised
    // gradient of nc (Antuono et al. 2010).
    constexpr bool kWithDiff = kDiff > 0;
    const Real tiny = w.tiny_r2();
    const Real* WCMPS_RESTRICT lgx = out.diffusion_gx;
    const Real* WCMPS_RESTRICT lgy = out.diffusion_gy;
    const Real* WCMPS_RESTRICT nut = out.nut;
    const Real* WCMPS_RESTRICT kr = out.kind_real;
    const Real* WCMPS_RESTRICT nc = out.nc;
    const Real hc = out.hydro_coef;
    const bool ca = out.av_compressive_only;
    // Largest kind that takes part in the diffusion (fluid 0, wall 1, dummy 2).
    const Real kdiff = out.diffusion_walls ? Real(kWall) : Real(kFluid);
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel default(none)                                                                 \
    firstprivate(n, x, y, u, v, kind, cells, w, lap_coef, grad_coef, out, tiny, lgx, lgy, nut, kr, \
                 nc, hc, ca, kdiff, bbp)
    for (auto [i, end] = detail::thread_share(cells, n); i < end; ++i) {
        if (kind[i] != kFluid) {
            zero_outputs<kWithNut, kWithDiff, kWithAv>(out, i);
            continue;
        }
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i];
        const Real nui = kWithNut ? nut[i] : Real(0);
        const Real nci = kWithDiff ? nc[i] : Real(0);
        const Real lxi = kDiff == 2 ? lgx[i] : Real(0), lyi = kDiff == 2 ? lgy[i] : Real(0);
        detail::Acc lu, lv, gxx, gsh, gyy, nx, ny, df, ax, ay;
        // loads: 4-5 Real per candidate, 6-8 accumulators.
        detail::for_each_candidate_culled(
            cells, *bbp, i, xi, yi, w.re2, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                const Real wij = w.masked_with_self(r2);
                const Real du = u[j] - ui, dv = v[j] - vi;
                lu.v[l] += du * wij;
                lv.v[l] += dv * wij;
                const Real s = wij / (r2 + tiny);
                gxx.v[l] += du * dx * s;
                gsh.v[l] += (du * dy + dv * dx) * s;
                gyy.v[l] += dv * dy * s;
                if constexpr (kWithNut) {
                    // Fluid neighbours only (VelocityDerivatives).
                    const Real dnu = nut[j] - nui;
                    const Real dn =
                        (kr[j] <= Real(kFluid) ? dnu : Real(0)) * s;  // |s| <= 1e30 / re^2
                    nx.v[l] += dn * dx;
                    ny.v[l] += dn * dy;
                }
                if constexpr (kWithAv) {
                    // Fluid pairs only: against a wall the pressure must stop the water, not a
                    // viscosity that would keep the wall pressure from building up.
                    const Real un = du * dx + dv * dy;
                    const Real uc = ca ? std::min(un, Real(0)) : un;
                    const Real q = (kr[j] == Real(kFluid) ? uc : Real(0)) * s;  // (u.r) w / r^2
                    ax.v[l] += q * dx;
                    ay.v[l] += q * dy;
                }
                if constexpr (kWithDiff) {
                    // Fluid neighbours (and wall-layer ones with diffusion_walls; the kind as a
                    // Real: VelocityDerivatives::kind_real).
                    const Real dnc = detail::pnd_pair_term<kDiff == 2>(nc, lgx, lgy, j, nci, lxi,
                                                                       lyi, dx, dy, hc);
                    df.v[l] += (kr[j] <= kdiff ? dnc : Real(0)) * wij;
                }
            });
        out.lap_u[i] = lap_coef * lu.sum();
        out.lap_v[i] = lap_coef * lv.sum();
        out.dudx[i] = grad_coef * gxx.sum();
        out.shear[i] = grad_coef * gsh.sum();
        out.dvdy[i] = grad_coef * gyy.sum();
        store_optional<kWithNut, kWithDiff, kWithAv>(out, i, grad_coef, nx, ny, df, ax, ay);
    }
}

/// The float copies and constants of a single-precision velocity-derivative pass.
struct ViscousSingleInputs {
    const float *x, *y, *u, *v, *kind, *nut, *nc, *lgx, *lgy;
    float re2, inv_re, tiny, hydro_coef, kdiff;
    bool compressive_only;
};
/// One target's sums, in the order of VelocityDerivatives' outputs.
struct ViscousSingleSums {
    float lu, lv, gxx, gsh, gyy, nx, ny, df, ax, ay;
};

template <bool kWithNut, int kDiff, bool kWithAv>
inline __attribute__((always_inline)) ViscousSingleSums viscous_single_target(
    const ViscousSingleInputs& in, const CellListView& cells, detail::CulledPass& pass, Index i,
    Real xi, Real yi, Real reach2) {
    namespace s = detail::simd;
    constexpr bool kWithDiff = kDiff > 0;
    const s::F vxi = s::set1(in.x[i]), vyi = s::set1(in.y[i]), ui = s::set1(in.u[i]),
               vi = s::set1(in.v[i]);
    const s::F nui = s::set1(kWithNut ? in.nut[i] : 0.0f);
    const s::F nci = s::set1(kWithDiff ? in.nc[i] : 0.0f);
    const s::F lxi = s::set1(kDiff == 2 ? in.lgx[i] : 0.0f),
               lyi = s::set1(kDiff == 2 ? in.lgy[i] : 0.0f);
    const s::F one = s::set1(1.0f), half = s::set1(0.5f), vre2 = s::set1(in.re2),
               vinv = s::set1(in.inv_re), vtiny = s::set1(in.tiny), vhc = s::set1(in.hydro_coef),
               vfluid = s::set1(float(kFluid)), vkdiff = s::set1(in.kdiff), z = s::zero();
    s::F lu = z, lv = z, gxx = z, gsh = z, gyy = z, nx = z, ny = z, df = z, ax = z, ay = z;
    detail::for_each_block_pair_culled(
        cells, pass, i, xi, yi, reach2, [&](auto load, s::M lanes) __attribute__((always_inline)) {
            const s::F dx = s::sub(load(in.x), vxi), dy = s::sub(load(in.y), vyi);
            const s::F r2 = s::fma(dy, dy, s::mul(dx, dx));
            const s::F t = s::fnma(s::sqrt(r2), vinv, one);
            const s::F wij = s::keep(s::lt(lanes, r2, vre2), s::mul(s::mul(t, t), t));
            const s::F du = s::sub(load(in.u), ui), dv = s::sub(load(in.v), vi);
            lu = s::fma(du, wij, lu);
            lv = s::fma(dv, wij, lv);
            const s::F sw = s::div(wij, s::add(r2, vtiny));
            gxx = s::fma(s::mul(du, dx), sw, gxx);
            gsh = s::fma(s::fma(du, dy, s::mul(dv, dx)), sw, gsh);
            gyy = s::fma(s::mul(dv, dy), sw, gyy);
            if constexpr (kWithNut || kWithDiff || kWithAv) {
                const s::F kj = load(in.kind);
                if constexpr (kWithNut) {
                    // Fluid neighbours only (VelocityDerivatives).
                    const s::F dnu = s::sub(load(in.nut), nui);
                    const s::F dn = s::mul(s::keep(s::le(lanes, kj, vfluid), dnu), sw);
                    nx = s::fma(dn, dx, nx);
                    ny = s::fma(dn, dy, ny);
                }
                if constexpr (kWithAv) {
                    const s::F un = s::fma(du, dx, s::mul(dv, dy));
                    const s::F uc = in.compressive_only ? s::min(un, z) : un;
                    const s::F q = s::mul(s::keep(s::eq(lanes, kj, vfluid), uc), sw);
                    ax = s::fma(q, dx, ax);
                    ay = s::fma(q, dy, ay);
                }
                if constexpr (kWithDiff) {
                    // detail::pnd_pair_term, in float
                    s::F dnc = s::sub(load(in.nc), nci);
                    if constexpr (kDiff == 2) {
                        const s::F c = s::fma(s::add(lxi, load(in.lgx)), dx,
                                              s::mul(s::add(lyi, load(in.lgy)), dy));
                        dnc = s::fnma(half, c, dnc);
                    } else {
                        dnc = s::fma(vhc, dy, dnc);
                    }
                    df = s::fma(s::keep(s::le(lanes, kj, vkdiff), dnc), wij, df);
                }
            }
        });
    ViscousSingleSums r;
    float out8[8];
    s::sums8({lu, lv, gxx, gsh, gyy, nx, ny, df}, out8);
    r.lu = out8[0], r.lv = out8[1], r.gxx = out8[2], r.gsh = out8[3], r.gyy = out8[4];
    r.nx = out8[5], r.ny = out8[6], r.df = out8[7];
    r.ax = kWithAv ? s::sum(ax) : 0.0f;
    r.ay = kWithAv ? s::sum(ay) : 0.0f;
    return r;
}

using Shift = detail::FloatCopies::Shift;

/// velocity_derivatives_impl in single precision (VelocityDerivatives::precision): the same sums
/// over the same kept blocks, two blocks per 16-lane vector, from float copies of the inputs (the
/// velocities relative to the centre of their range, the continuity PND to its largest value,
/// so that their differences keep their digits).
template <bool kWithNut, int kDiff, bool kWithAv>
void velocity_derivatives_single(Index n, const Real* x, const Real* y, const Real* u,
                                 const Real* v, const std::int32_t* WCMPS_RESTRICT kind,
                                 const CellListView& cells, const CubicWeight& w, Real lap_coef,
                                 Real grad_coef, const VelocityDerivatives& out) {
    constexpr bool kWithDiff = kDiff > 0;
    const bool reads_kind = kWithNut || kWithDiff || kWithAv;
    const detail::FloatCopies fc(x, y, n,
                                 {{u, Shift::Centre},
                                  {v, Shift::Centre},
                                  {reads_kind ? out.kind_real : nullptr},
                                  {kWithNut ? out.nut : nullptr},
                                  {kWithDiff ? out.nc : nullptr, Shift::Max},
                                  {kDiff == 2 ? out.diffusion_gx : nullptr},
                                  {kDiff == 2 ? out.diffusion_gy : nullptr}});
    const ViscousSingleInputs in{fc.x(),
                                 fc.y(),
                                 fc.field(0),
                                 fc.field(1),
                                 fc.field(2),
                                 fc.field(3),
                                 fc.field(4),
                                 fc.field(5),
                                 fc.field(6),
                                 static_cast<float>(w.re2),
                                 static_cast<float>(w.inv_re),
                                 w.tiny_r2_single(),
                                 static_cast<float>(out.hydro_coef),
                                 out.diffusion_walls ? float(kWall) : float(kFluid),
                                 out.av_compressive_only};
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel default(none) \
    firstprivate(n, x, y, kind, cells, w, lap_coef, grad_coef, out, in, bbp)
    for (auto [i, end] = detail::thread_share(cells, n); i < end; ++i) {
        if (kind[i] != kFluid) {
            zero_outputs<kWithNut, kWithDiff, kWithAv>(out, i);
            continue;
        }
        const ViscousSingleSums r =
            viscous_single_target<kWithNut, kDiff, kWithAv>(in, cells, *bbp, i, x[i], y[i], w.re2);
        out.lap_u[i] = lap_coef * Real(r.lu);
        out.lap_v[i] = lap_coef * Real(r.lv);
        out.dudx[i] = grad_coef * Real(r.gxx);
        out.shear[i] = grad_coef * Real(r.gsh);
        out.dvdy[i] = grad_coef * Real(r.gyy);
        if constexpr (kWithNut) {
            out.gx_nut[i] = grad_coef * Real(r.nx);
            out.gy_nut[i] = grad_coef * Real(r.ny);
        }
        if constexpr (kWithDiff) out.diffusion[i] = r.df;
        if constexpr (kWithAv) {
            out.av_x[i] = r.ax;
            out.av_y[i] = r.ay;
        }
    }
}
}  // namespace

template <class Weight>
void velocity_derivatives(Index n, const Real* x, const Real* y, const Real* u, const Real* v,
                          const std::int32_t* kind, const CellListView& cells, const Weight& w,
                          Real lap_coef, Real grad_coef, const VelocityDerivatives& out) {
    const bool t = out.nut != nullptr, d = out.diffusion != nullptr, v2 = out.av_x != nullptr;
    const bool dg = d && out.diffusion_gx != nullptr;
    if ((t || d || v2) && out.kind_real == nullptr)
        throw std::invalid_argument(
            "velocity_derivatives: nu_t, the diffusion and the acoustic "
            "viscosity need kind_real");
    // Compile-time flags: no conditional loads in the block loop.
    const int key = (dg ? 8 : 0) | (t ? 4 : 0) | (d ? 2 : 0) | (v2 ? 1 : 0);
    const bool single = out.precision == Precision::Single;
    if constexpr (!std::is_same_v<Weight, CubicWeight>)
        if (single)
            throw std::invalid_argument(
                "velocity_derivatives: single precision takes the cubic weight of WC-MPS only");
    switch (key) {
#define WCMPS_CASE(K, T, D, A)                                                                 \
    case K:                                                                                    \
        if constexpr (std::is_same_v<Weight, CubicWeight>)                                     \
            if (single) {                                                                      \
                velocity_derivatives_single<T, D, A>(n, x, y, u, v, kind, cells, w, lap_coef,  \
                                                     grad_coef, out);                          \
                break;                                                                         \
            }                                                                                  \
        velocity_derivatives_impl<T, D, A>(n, x, y, u, v, kind, cells, w, lap_coef, grad_coef, \
                                           out);                                               \
        break;
        WCMPS_CASE(0, false, 0, false)
        WCMPS_CASE(1, false, 0, true)
        WCMPS_CASE(2, false, 1, false)
        WCMPS_CASE(3, false, 1, true)
        WCMPS_CASE(4, true, 0, false)
        WCMPS_CASE(5, true, 0, true)
        WCMPS_CASE(6, true, 1, false)
        WCMPS_CASE(7, true, 1, true)
        WCMPS_CASE(10, false, 2, false)
        WCMPS_CASE(11, false, 2, true)
        WCMPS_CASE(14, true, 2, false)
        WCMPS_CASE(15, true, 2, true)
#undef WCMPS_CASE
    }
}

void sps_eddy_viscosity(Index n, const std::int32_t* kind, const Real* dudx, const Real* shear,
                        const Real* dvdy, Real cs, Real l0, Real* nu_t) {
    const Real c = (cs * l0) * (cs * l0);
#pragma omp parallel for default(none) firstprivate(n, kind, dudx, shear, dvdy, c, nu_t) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real sxx = dudx[i], syy = dvdy[i], sxy = Real(0.5) * shear[i];
        const Real ss = sxx * sxx + syy * syy + 2 * sxy * sxy;  // S_ab S_ab
        nu_t[i] = kind[i] == kFluid ? c * std::sqrt(2 * ss) : Real(0);
    }
}

void sps_acceleration(Index n, const std::int32_t* kind, const Real* dudx, const Real* shear,
                      const Real* dvdy, const Real* gx_nut, const Real* gy_nut, Real* ax,
                      Real* ay) {
#pragma omp parallel for default(none) \
    firstprivate(n, kind, dudx, shear, dvdy, gx_nut, gy_nut, ax, ay) schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real sxx = dudx[i], syy = dvdy[i], sxy = Real(0.5) * shear[i];
        const bool f = kind[i] == kFluid;
        ax[i] = f ? 2 * (sxx * gx_nut[i] + sxy * gy_nut[i]) : Real(0);
        ay[i] = f ? 2 * (sxy * gx_nut[i] + syy * gy_nut[i]) : Real(0);
    }
}

template <class Weight>
void scalar_gradient(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                     const Real* WCMPS_RESTRICT phi, const std::int32_t* kind,
                     const CellListView& cells, const Weight& w, Real coef, Real* gx, Real* gy) {
    const Real tiny = w.tiny_r2();
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, phi, kind, cells, w, coef, gx, gy, tiny) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind && kind[i] != kFluid) {
            gx[i] = gy[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], pi = phi[i];
        detail::Acc ax, ay;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                // self pair kept: phi_j - phi_i = 0 there (weight.hpp, masked_with_self)
                const Real s = (phi[j] - pi) * w.masked_with_self(r2) / (r2 + tiny);
                ax.v[l] += s * dx;
                ay.v[l] += s * dy;
            });
        gx[i] = coef * ax.sum();
        gy[i] = coef * ay.sum();
    }
}

template <class Weight>
void scalar_laplacian(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                      const Real* WCMPS_RESTRICT phi, const std::int32_t* kind,
                      const CellListView& cells, const Weight& w, Real coef, Real* lap) {
#pragma omp parallel for default(none) firstprivate(n, x, y, phi, kind, cells, w, coef, lap) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind && kind[i] != kFluid) {
            lap[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], pi = phi[i];
        detail::Acc acc;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                acc.v[l] += (phi[j] - pi) * w.masked_with_self(dx * dx + dy * dy);
            });
        lap[i] = coef * acc.sum();
    }
}

template <class Weight>
void divergence(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                const std::int32_t* kind, const CellListView& cells, const Weight& w, Real coef,
                Real* div) {
    const Real tiny = w.tiny_r2();
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, u, v, kind, cells, w, coef, div, tiny) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind && kind[i] != kFluid) {
            div[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i];
        detail::Acc acc;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                // self pair kept: dx = dy = 0 there (weight.hpp, masked_with_self)
                acc.v[l] +=
                    ((u[j] - ui) * dx + (v[j] - vi) * dy) * w.masked_with_self(r2) / (r2 + tiny);
            });
        div[i] = coef * acc.sum();
    }
}

#define WCMPS_INSTANTIATE(W)                                                                     \
    template void velocity_derivatives<W>(Index, const Real*, const Real*, const Real*,          \
                                          const Real*, const std::int32_t*, const CellListView&, \
                                          const W&, Real, Real, const VelocityDerivatives&);     \
    template void scalar_gradient<W>(Index, const Real*, const Real*, const Real*,               \
                                     const std::int32_t*, const CellListView&, const W&, Real,   \
                                     Real*, Real*);                                              \
    template void scalar_laplacian<W>(Index, const Real*, const Real*, const Real*,              \
                                      const std::int32_t*, const CellListView&, const W&, Real,  \
                                      Real*);                                                    \
    template void divergence<W>(Index, const Real*, const Real*, const Real*, const Real*,       \
                                const std::int32_t*, const CellListView&, const W&, Real, Real*);
WCMPS_INSTANTIATE(CubicWeight)
WCMPS_INSTANTIATE(KoshizukaWeight)
#undef WCMPS_INSTANTIATE

}  // namespace wcmps::kernels
