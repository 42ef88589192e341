// SPDX-License-Identifier: MIT
#include "kernels/pressure.hpp"

#include <cmath>
#include <limits>

#include "kernels/weight.hpp"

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
                       Real* p, std::int32_t* surface) {
    const Real b = eos.stiffness();
    const Real inv_n0 = 1 / eos.n0;
    const Real beta = eos.beta;
    const Real pmin = eos.clip_negative ? Real(0) : -std::numeric_limits<Real>::infinity();
    const bool dummy_p = eos.dummy_pressure;
    const Real gamma = eos.gamma;
#pragma omp parallel for default(none) \
    shared(n, nd, kind, p, surface, b, inv_n0, beta, pmin, dummy_p, gamma) schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real r = nd[i] * inv_n0;
        const bool carries = kind[i] != kDummy || dummy_p;
        const bool free_surface = r < beta;
        Real pi = b * (pow_gamma(r, gamma) - Real(1));
        pi = pi > pmin ? pi : pmin;
        p[i] = (carries && !free_surface) ? pi : Real(0);
        surface[i] = (kind[i] == kFluid && free_surface) ? 1 : 0;
    }
}

void dummy_pressure_from_parent(Index n, const std::int32_t* kind, const std::int32_t* parent,
                                const Index* index_of_id, const Real* y, Real rho0_g, Real* p) {
    // Reads only wall-layer pressures and writes only dummies: no race.
#pragma omp parallel for default(none) shared(n, kind, parent, index_of_id, y, rho0_g, p) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kDummy) continue;
        const Index j = index_of_id[parent[i]];
        const Real pw = p[j];
        p[i] = pw > 0 ? pw + rho0_g * (y[j] - y[i]) : Real(0);
    }
}

void neighbour_min(Index n, const Real* x, const Real* y, const Real* p,
                   const CellListView& cells, Real re, Real* p_min) {
    // Neighbours at r = re within round-off (lattice points) have w = 0: exclude them so that
    // the minimum does not depend on the rounding of the positions.
    const Real re2 = re * re * (1 - 1e-9);
    const Real kInf = std::numeric_limits<Real>::infinity();
#pragma omp parallel for default(none) shared(n, x, y, p, cells, re2, p_min, kInf) schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real xi = x[i], yi = y[i];
        Real m = p[i];
        for (const IndexRange r : cells.stencil(i)) {
#pragma omp simd reduction(min : m)
            for (Index j = r.begin; j < r.end; ++j) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real pj = (dx * dx + dy * dy < re2) ? p[j] : kInf;
                m = pj < m ? pj : m;
            }
        }
        p_min[i] = m;
    }
}

namespace {
template <GradientForm F>
inline Real pair_term(Real pi, Real pj, Real hi, Real hj, Real ni, Real nj) {
    if constexpr (F == GradientForm::Plain) {
        return pj - pi;
    } else if constexpr (F == GradientForm::MinI) {
        return pj - hi;
    } else if constexpr (F == GradientForm::Symmetric) {
        return pi + pj;
    } else if constexpr (F == GradientForm::Cmps) {
        return pi + pj - hi - hj;
    } else if constexpr (F == GradientForm::CmpsI) {
        return pi + pj - 2 * hi;
    } else {
        return ni * pj / nj + nj * pi / ni;
    }
}

template <GradientForm F, class Weight>
void gradient_impl(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                   const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT h,
                   const Real* WCMPS_RESTRICT nd, const std::int32_t* WCMPS_RESTRICT kind,
                   const CellListView& cells, const Weight& w, Real coef, Real* WCMPS_RESTRICT gx,
                   Real* WCMPS_RESTRICT gy) {
    const Real re2 = w.re2;
#pragma omp parallel for default(none) \
    shared(n, x, y, p, h, nd, kind, cells, w, coef, gx, gy, re2) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            gx[i] = 0;
            gy[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], pi = p[i];
        const Real hi =
            (F == GradientForm::MinI || F == GradientForm::Cmps || F == GradientForm::CmpsI)
                ? h[i]
                : Real(0);
        const Real ni = (F == GradientForm::PndWeighted) ? nd[i] : Real(1);
        Real ax = 0, ay = 0;
        for (const IndexRange r : cells.stencil(i)) {
            // loads: 2-5 Real per candidate; out-of-range and self pairs get w = 0, and their
            // r2 is replaced by re2 so that 1/r2 stays finite.
#pragma omp simd reduction(+ : ax, ay)
            for (Index j = r.begin; j < r.end; ++j) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                const bool in = (r2 > Real(0)) & (r2 < re2);
                const Real wij = w.masked(r2);
                const Real hj =
                    (F == GradientForm::Cmps) ? h[j] : Real(0);
                const Real nj = (F == GradientForm::PndWeighted) ? nd[j] : Real(1);
                const Real s = pair_term<F>(pi, p[j], hi, hj, ni, nj) * wij / (in ? r2 : re2);
                ax += s * dx;
                ay += s * dy;
            }
        }
        gx[i] = coef * ax;
        gy[i] = coef * ay;
    }
}
}  // namespace

template <class Weight>
void pressure_gradient(GradientForm form, Index n, const Real* x, const Real* y, const Real* p,
                       const Real* p_min, const Real* nd, const std::int32_t* kind,
                       const CellListView& cells, const Weight& w, Real coef, Real* gx,
                       Real* gy) {
    switch (form) {
        case GradientForm::Plain:
            gradient_impl<GradientForm::Plain>(n, x, y, p, p_min, nd, kind, cells, w, coef, gx, gy);
            break;
        case GradientForm::MinI:
            gradient_impl<GradientForm::MinI>(n, x, y, p, p_min, nd, kind, cells, w, coef, gx, gy);
            break;
        case GradientForm::Symmetric:
            gradient_impl<GradientForm::Symmetric>(n, x, y, p, p_min, nd, kind, cells, w, coef, gx,
                                                   gy);
            break;
        case GradientForm::Cmps:
            gradient_impl<GradientForm::Cmps>(n, x, y, p, p_min, nd, kind, cells, w, coef, gx, gy);
            break;
        case GradientForm::CmpsI:
            gradient_impl<GradientForm::CmpsI>(n, x, y, p, p_min, nd, kind, cells, w, coef, gx, gy);
            break;
        case GradientForm::PndWeighted:
            gradient_impl<GradientForm::PndWeighted>(n, x, y, p, p_min, nd, kind, cells, w, coef,
                                                     gx, gy);
            break;
    }
}

template void pressure_gradient<CubicWeight>(GradientForm, Index, const Real*, const Real*,
                                             const Real*, const Real*, const Real*,
                                             const std::int32_t*, const CellListView&,
                                             const CubicWeight&, Real, Real*, Real*);
template void pressure_gradient<KoshizukaWeight>(GradientForm, Index, const Real*, const Real*,
                                                 const Real*, const Real*, const Real*,
                                                 const std::int32_t*, const CellListView&,
                                                 const KoshizukaWeight&, Real, Real*, Real*);

}  // namespace wcmps::kernels
