// SPDX-License-Identifier: MIT
#include "kernels/pressure.hpp"

#include "kernels/detail/gradient_single.hpp"
#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/weight.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace wcmps::kernels {

namespace {
inline Real pow_gamma(Real r, Real gamma) {
    if (gamma == Real(7)) {
        const Real r2 = r * r, r4 = r2 * r2;
        return r4 * r2 * r;
    }
    return std::pow(r, gamma);
}
}  // namespace

Real tait_pressure(Real n_over_n0, const EosParams& eos) {
    return eos.stiffness() * (pow_gamma(n_over_n0, eos.gamma) - Real(1));
}

void equation_of_state(Index n, const Real* nd, const std::int32_t* kind, const EosParams& eos,
                       Real* p, std::int32_t* surface, const Real* n_fluid) {
    const Real b = eos.stiffness();
    const Real inv_n0 = 1 / eos.n0;
    const Real beta = eos.beta;
    const Real pmin = eos.clip_negative ? Real(0) : -std::numeric_limits<Real>::infinity();
    const Real gamma = eos.gamma;
#pragma omp parallel for default(none) \
    firstprivate(n, nd, kind, p, surface, b, inv_n0, beta, pmin, gamma, n_fluid) schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real rs = nd[i] * inv_n0;
        const Real r = (n_fluid && kind[i] == kFluid) ? n_fluid[i] * inv_n0 : rs;
        const bool carries = kind[i] != kDummy;
        const bool free_surface = rs < beta;
        Real pi = b * (pow_gamma(r, gamma) - Real(1));
        pi = pi > pmin ? pi : pmin;
        p[i] = (carries && !free_surface) ? pi : Real(0);
        surface[i] = (kind[i] == kFluid && free_surface) ? 1 : 0;
    }
    // Wall-layer particles on the continuity PND (remedies.pnd_walls). A separate loop, so that
    // the one above compiles (and rounds) as it does without the switch.
    if (!eos.walls_continuity || !n_fluid) return;
#pragma omp parallel for default(none) \
    firstprivate(n, nd, kind, p, b, inv_n0, beta, pmin, gamma, n_fluid) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kWall || nd[i] * inv_n0 < beta) continue;
        Real pi = b * (pow_gamma(n_fluid[i] * inv_n0, gamma) - Real(1));
        p[i] = pi > pmin ? pi : pmin;
    }
}

void bulk_viscous_pressure(Index n, const std::int32_t* kind, const std::int32_t* surface,
                           const Real* div, Real coef, Real p_min, Real* p) {
#pragma omp parallel for default(none) firstprivate(n, kind, surface, div, coef, p_min, p) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid || surface[i]) continue;
        const Real pi = p[i] - coef * div[i];
        p[i] = pi > p_min ? pi : p_min;
    }
}

void dummy_pressure_from_parent(Index n, const std::int32_t* kind, const std::int32_t* parent,
                                const Index* index_of_id, const Real* y, Real rho0_g, Real* p) {
    // Reads only wall-layer pressures and writes only dummies: no race.
#pragma omp parallel for default(none) firstprivate(n, kind, parent, index_of_id, y, rho0_g, p) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kDummy) continue;
        const Index j = index_of_id[parent[i]];
        const Real pw = p[j];
        p[i] = pw > 0 ? pw + rho0_g * (y[j] - y[i]) : Real(0);
    }
}

template <class Weight>
void pressure_smoothing(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                        const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT kind,
                        const std::int32_t* WCMPS_RESTRICT surface, const CellListView& cells,
                        const Weight& w, Real kappa, Real rho0_g, Real* WCMPS_RESTRICT p_out) {
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, p, kind, surface, cells, w, kappa, rho0_g, p_out) schedule(static)
    for (Index i = 0; i < n; ++i) {
        const bool target = (kind[i] == Real(kFluid) && !surface[i]) || kind[i] == Real(kWall);
        if (!target) {
            p_out[i] = p[i];
            continue;
        }
        const Real xi = x[i], yi = y[i], pi = p[i];
        detail::Acc num, den;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real kj = kind[j];
                const Real wij = kj != Real(kDummy) ? w.masked(dx * dx + dy * dy) : Real(0);
                num.v[l] += wij * (p[j] - pi + rho0_g * dy);
                den.v[l] += wij;
            });
        const Real d = den.sum();
        p_out[i] = d > 0 ? pi + kappa * num.sum() / d : pi;
    }
}

template void pressure_smoothing<CubicWeight>(Index, const Real*, const Real*, const Real*,
                                              const Real*, const std::int32_t*, const CellListView&,
                                              const CubicWeight&, Real, Real, Real*);

template <class Weight>
void wall_pressure_from_fluid(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                              const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT kind,
                              const CellListView& cells, const Weight& w, Real rho0_g, Real p_min,
                              bool with_dummies, Real* WCMPS_RESTRICT p_out) {
    const Real last = with_dummies ? kDummy : kWall;  // kinds kWall..last are targets
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, p, kind, cells, w, rho0_g, p_min, last, p_out) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] < kWall || kind[i] > last) {
            p_out[i] = p[i];
            continue;
        }
        const Real xi = x[i], yi = y[i];
        detail::Acc num, den;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real kj = kind[j];
                const Real wij = kj == Real(kFluid) ? w.masked(dx * dx + dy * dy) : Real(0);
                num.v[l] += wij * (p[j] + rho0_g * dy);
                den.v[l] += wij;
            });
        const Real d = den.sum();
        const Real pw = d > 0 ? num.sum() / d : Real(0);
        p_out[i] = pw > p_min ? pw : p_min;
    }
}

template void wall_pressure_from_fluid<CubicWeight>(Index, const Real*, const Real*, const Real*,
                                                    const Real*, const CellListView&,
                                                    const CubicWeight&, Real, Real, bool, Real*);
template void wall_pressure_from_fluid<iisph::CubicSpline2D>(Index, const Real*, const Real*,
                                                             const Real*, const Real*,
                                                             const CellListView&,
                                                             const iisph::CubicSpline2D&, Real,
                                                             Real, bool, Real*);

void neighbour_min(Index n, const Real* x, const Real* y, const Real* p, const CellListView& cells,
                   Real re, Real* p_min) {
    // Neighbours at r = re within round-off (lattice points) have w = 0: exclude them so that
    // the minimum does not depend on the rounding of the positions.
    const Real re2 = re * re * (1 - 1e-9);
    const Real kInf = std::numeric_limits<Real>::infinity();
#pragma omp parallel for default(none) firstprivate(n, x, y, p, cells, re2, p_min, kInf) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real xi = x[i], yi = y[i];
        Real m[detail::kLanes];
        for (int l = 0; l < detail::kLanes; ++l)
            m[l] = p[i];
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real pj = (dx * dx + dy * dy < re2) ? p[j] : kInf;
                m[l] = pj < m[l] ? pj : m[l];
            });
        Real mm = m[0];
        for (int l = 1; l < detail::kLanes; ++l)
            mm = m[l] < mm ? m[l] : mm;
        p_min[i] = mm;
    }
}

namespace detail {
/// q = p / n once per particle: the pair term n_i p_j / n_j + n_j p_i / n_i of the
/// pnd-weighted form then takes one load instead of a division per pair (bench/README). Every
/// particle is a source j.
void pressure_over_density(Index n, const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT nd,
                           Real* WCMPS_RESTRICT q) {
#pragma omp parallel for default(none) firstprivate(n, p, nd, q) schedule(static)
    for (Index i = 0; i < n; ++i)
        q[i] = p[i] / nd[i];
}
}  // namespace detail

namespace {
template <GradientForm F>
inline Real pair_term(Real pi, Real pj, Real hi, Real hj) {
    if constexpr (F == GradientForm::Plain) {
        return pj - pi;
    } else if constexpr (F == GradientForm::MinI) {
        return pj - hi;
    } else if constexpr (F == GradientForm::Symmetric) {
        return pi + pj;
    } else if constexpr (F == GradientForm::Cmps) {
        return pi + pj - hi - hj;
    } else {
        static_assert(F == GradientForm::CmpsI, "PndWeighted is formed in gradient_impl");
        return pi + pj - 2 * hi;
    }
}

/// The pair value P_ij of the form F before e_ij (method.md §1.4); MinI and CmpsI subtract their
/// p-hat_i terms after the sum.
template <GradientForm F>
inline __attribute__((always_inline)) Real pair_value(Index j, Real pi, Real pj, Real hi,
                                                      const Real* WCMPS_RESTRICT h_in, Real ni,
                                                      Real qi, const Real* WCMPS_RESTRICT q,
                                                      const Real* WCMPS_RESTRICT nd) {
    if constexpr (F == GradientForm::MinI) {
        return pj;
    } else if constexpr (F == GradientForm::CmpsI) {
        return pi + pj;
    } else if constexpr (F == GradientForm::PndWeighted) {
        // n_i p_j / n_j + n_j p_i / n_i with p / n from the first pass (q).
        return ni * q[j] + nd[j] * qi;
    } else {
        const Real hj = (F == GradientForm::Cmps) ? h_in[j] : Real(0);
        return pair_term<F>(pi, pj, hi, hj);
    }
}

/// The smallest of the per-lane minima, in lane order.
inline Real lane_min(const Real (&mn)[detail::kLanes]) {
    Real m = mn[0];
    for (int l = 1; l < detail::kLanes; ++l)
        m = mn[l] < m ? mn[l] : m;
    return m;
}

/// One pass: the pressure gradient, and (for the forms that need only p-hat_i) the
/// neighbourhood minimum in the same pass:
///   sum_j (p_j - p-hat_i) e_ij      = sum_j p_j e_ij - p-hat_i sum_j e_ij            (MinI)
///   sum_j (p_i + p_j - 2 p-hat_i) e = sum_j (p_i + p_j) e_ij - 2 p-hat_i sum_j e_ij  (CmpsI)
/// with e_ij = (r_j - r_i) w_ij / r_ij^2. Optionally flags the particles that have another
/// particle closer than `near`, so that the collision pass can skip the others.
template <GradientForm F, bool kFlag, class Weight>
void gradient_impl(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                   const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT h_in,
                   const Real* WCMPS_RESTRICT nd, const std::int32_t* WCMPS_RESTRICT kind,
                   const CellListView& cells, const Weight& w, Real coef, const GradientExtras& ex,
                   Real* WCMPS_RESTRICT gx, Real* WCMPS_RESTRICT gy) {
    constexpr bool kFusedMin = (F == GradientForm::MinI || F == GradientForm::CmpsI);
    const Real tiny = w.tiny_r2();
    const Real min_re2 = w.re2 * (1 - 1e-9);  // as neighbour_min: r = re within round-off excluded
    const Real kInf = std::numeric_limits<Real>::infinity();
    constexpr bool flag = kFlag;  // compile-time: no conditional loads in the simd loop
    const Real near2 = ex.near * ex.near;
    Real* WCMPS_RESTRICT h_out = ex.p_min_out;
    std::int32_t* WCMPS_RESTRICT near_flag = ex.near_flag;
    Real* WCMPS_RESTRICT q = ex.p_over_n;
    if constexpr (F == GradientForm::PndWeighted) detail::pressure_over_density(n, p, nd, q);
    // Blocks beyond re add nothing: w = 0, the minimum and the flag test r2 < re^2 themselves.
    detail::CulledPass pass(x, y, n);
    detail::CulledPass* bbp = &pass;
#pragma omp parallel default(none)                                                               \
    firstprivate(n, x, y, p, h_in, nd, kind, cells, w, coef, gx, gy, tiny, min_re2, kInf, near2, \
                 h_out, near_flag, q, bbp)
    for (auto [i, end] = detail::thread_share(cells, n); i < end; ++i) {
        if (kind[i] != kFluid) {
            gx[i] = 0;
            gy[i] = 0;
            if (h_out) h_out[i] = p[i];
            if constexpr (flag) near_flag[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], pi = p[i];
        const Real hi = (F == GradientForm::Cmps) ? h_in[i] : Real(0);
        const Real ni = (F == GradientForm::PndWeighted) ? nd[i] : Real(1);
        const Real qi = (F == GradientForm::PndWeighted) ? q[i] : Real(0);  // p_i / n_i
        detail::Acc sx, sy, tx, ty, cl;
        Real mn[detail::kLanes];
        for (int l = 0; l < detail::kLanes; ++l)
            mn[l] = pi;
        // loads: 2-5 Real per candidate; out-of-range pairs get w = 0. The self pair is kept
        // (weight.hpp, masked_with_self): e is finite there and every sum multiplies it by dx or
        // dy, which are 0; the collision flag and the minimum test r2 themselves.
        detail::for_each_candidate_culled(
            cells, *bbp, i, xi, yi, w.re2, [&](Index j, int l) __attribute__((always_inline)) {
                const Real dx = x[j] - xi, dy = y[j] - yi, pj = p[j];
                const Real r2 = dx * dx + dy * dy;
                const Real e = w.masked_with_self(r2) / (r2 + tiny);
                const Real pair = pair_value<F>(j, pi, pj, hi, h_in, ni, qi, q, nd);
                sx.v[l] += pair * e * dx;
                sy.v[l] += pair * e * dy;
                if constexpr (kFusedMin) {
                    tx.v[l] += e * dx;
                    ty.v[l] += e * dy;
                    const Real pm = r2 < min_re2 ? pj : kInf;
                    mn[l] = pm < mn[l] ? pm : mn[l];
                }
                if constexpr (flag) cl.v[l] += ((r2 > Real(0)) & (r2 < near2)) ? Real(1) : Real(0);
            });
        Real ax = sx.sum(), ay = sy.sum();
        const Real bx = tx.sum(), by = ty.sum(), close = cl.sum();
        const Real m = lane_min(mn);
        if constexpr (F == GradientForm::MinI) {
            ax -= m * bx;
            ay -= m * by;
        } else if constexpr (F == GradientForm::CmpsI) {
            ax -= 2 * m * bx;
            ay -= 2 * m * by;
        }
        gx[i] = coef * ax;
        gy[i] = coef * ay;
        if (h_out) h_out[i] = kFusedMin ? m : (F == GradientForm::Cmps ? h_in[i] : pi);
        if constexpr (flag) near_flag[i] = close > 0 ? 1 : 0;
    }
}

}  // namespace

bool needs_separate_pmin(GradientForm form) {
    return form == GradientForm::Cmps;
}

template <class Weight>
void pressure_gradient(GradientForm form, Index n, const Real* x, const Real* y, const Real* p,
                       const Real* p_min, const Real* nd, const std::int32_t* kind,
                       const CellListView& cells, const Weight& w, Real coef, Real* gx, Real* gy,
                       const GradientExtras& ex) {
    if (form == GradientForm::PndWeighted && ex.p_over_n == nullptr)
        throw std::invalid_argument(
            "pressure_gradient: the pnd-weighted form needs GradientExtras::p_over_n (n Real of "
            "scratch)");
    if (ex.precision == Precision::Single) {
        if constexpr (std::is_same_v<Weight, CubicWeight>)
            detail::pressure_gradient_single(form, n, x, y, p, p_min, nd, kind, cells, w, coef, gx,
                                             gy, ex);
        else
            throw std::invalid_argument(
                "pressure_gradient: single precision takes the cubic weight of WC-MPS only");
        return;
    }
    detail::with_gradient_form(form, ex.near_flag != nullptr, [&]<GradientForm F, bool kFlag>() {
        gradient_impl<F, kFlag>(n, x, y, p, p_min, nd, kind, cells, w, coef, ex, gx, gy);
    });
}

template void pressure_gradient<CubicWeight>(GradientForm, Index, const Real*, const Real*,
                                             const Real*, const Real*, const Real*,
                                             const std::int32_t*, const CellListView&,
                                             const CubicWeight&, Real, Real*, Real*,
                                             const GradientExtras&);
template void pressure_gradient<KoshizukaWeight>(GradientForm, Index, const Real*, const Real*,
                                                 const Real*, const Real*, const Real*,
                                                 const std::int32_t*, const CellListView&,
                                                 const KoshizukaWeight&, Real, Real*, Real*,
                                                 const GradientExtras&);

}  // namespace wcmps::kernels
