// SPDX-License-Identifier: MIT
#include "kernels/linear/iisph_jacobi.hpp"

#include "kernels/detail/iisph_checks.hpp"
#include "kernels/detail/neighbor_blocks.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace wcmps::kernels::iisph {

using checks::average_over_compressed;
using checks::kNeedDt;
using checks::kNeedMass;
using checks::validate;

namespace {

/// §5 step 8, first pass: S_i = sum_j d_ij p_j^l = -dt^2 sum_{j fluid} (m/rho_j^2) p_j grad W_ij.
void displacement_sums(const Particles& pt, const Real* WCMPS_RESTRICT p_in,
                       const CellListView& cells, const CubicSpline2D& w, const Params& prm,
                       Real* WCMPS_RESTRICT sx, Real* WCMPS_RESTRICT sy) {
    const Index n = pt.n;
    const Real* WCMPS_RESTRICT x = pt.x;
    const Real* WCMPS_RESTRICT y = pt.y;
    const Real* WCMPS_RESTRICT kind = pt.kind;
    const Real* WCMPS_RESTRICT rho = pt.rho;
    const Real dt = prm.dt, m = prm.mass;
    const Real ks = -dt * dt * m;
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, kind, rho, p_in, cells, w, ks, sx, sy) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            sx[i] = sy[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i];
        detail::Acc ax, ay;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real rx = xi - x[j], ry = yi - y[j];
                const Real f = w.grad_factor(rx * rx + ry * ry);
                const Real rj = rho[j];
                // Fluid neighbours only; boundary entries of p_in and rho are never used.
                const Real q = kj == Real(kFluid) ? p_in[j] / (rj * rj) : Real(0);
                ax.v[l] += q * f * rx;
                ay.v[l] += q * f * ry;
            });
        sx[i] = ks * ax.sum();
        sy[i] = ks * ay.sum();
    }
}

/// §5 step 8, second pass: sigma_i, the relaxed Jacobi update p^{l+1} and the predicted density
/// error err_i.
void jacobi_update(const Particles& pt, const PressureSystem& sys, const Real* WCMPS_RESTRICT p_in,
                   const CellListView& cells, const CubicSpline2D& w, const Params& prm,
                   const JacobiScratch& scratch, Real* WCMPS_RESTRICT p_out) {
    const Index n = pt.n;
    const Real* WCMPS_RESTRICT x = pt.x;
    const Real* WCMPS_RESTRICT y = pt.y;
    const Real* WCMPS_RESTRICT kind = pt.kind;
    const Real* WCMPS_RESTRICT vb = pt.vb;
    const Real* WCMPS_RESTRICT rho = pt.rho;
    const Real* WCMPS_RESTRICT dii_x = sys.dii_x;
    const Real* WCMPS_RESTRICT dii_y = sys.dii_y;
    const Real* WCMPS_RESTRICT rho_adv = sys.rho_adv;
    const Real* WCMPS_RESTRICT aii = sys.aii;
    const Real m = prm.mass, rho0 = prm.rho0, dt = prm.dt, omega = prm.omega;
    const bool absolute = prm.absolute_error;
    const Real tiny = kTinyAii * dt * dt * w.inv_h * w.inv_h;
    const Real* WCMPS_RESTRICT sx = scratch.sx;
    const Real* WCMPS_RESTRICT sy = scratch.sy;
    Real* WCMPS_RESTRICT err = scratch.err;
#pragma omp parallel for default(none)                                                            \
    firstprivate(n, x, y, kind, vb, rho, dii_x, dii_y, rho_adv, aii, p_in, cells, w, m, rho0, dt, \
                 omega, tiny, sx, sy, err, p_out, absolute) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            p_out[i] = err[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], pi = p_in[i], rhoi = rho[i];
        const Real kpi = dt * dt * m * pi / (rhoi * rhoi);  // d_ji p_i = kpi grad W_ij
        detail::Acc gx, gy, t;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real rx = xi - x[j], ry = yi - y[j];
                const Real f = w.grad_factor(rx * rx + ry * ry);
                const Real wx = f * rx, wy = f * ry;
                const bool fluid = kj == Real(kFluid);
                // S_i.grad W_ij enters with m (fluid j) or Psi_b (boundary b): gathered as G_i.
                const Real c = fluid ? m : rho0 * vb[j];
                gx.v[l] += c * wx;
                gy.v[l] += c * wy;
                // Fluid j only: m (-d_jj p_j - (S_j - d_ji p_i)).grad W_ij.
                const Real pj = p_in[j];
                const Real ex = -dii_x[j] * pj - sx[j] + kpi * wx;
                const Real ey = -dii_y[j] * pj - sy[j] + kpi * wy;
                t.v[l] += fluid ? m * (ex * wx + ey * wy) : Real(0);
            });
        const Real sigma = sx[i] * gx.sum() + sy[i] * gy.sum() + t.sum();
        const Real a = aii[i];
        Real pn = 0;
        if (std::abs(a) > tiny) {  // else isolated: p = 0
            pn = (1 - omega) * pi + omega / a * (rho0 - rho_adv[i] - sigma);
            pn = pn > 0 ? pn : Real(0);  // clamp p >= 0
        }
        p_out[i] = pn;
        // Predicted density error rho_i^{l+1} - rho0 = rho_adv + a_ii p^{l+1} + sigma - rho0.
        const Real e = rho_adv[i] + a * pn + sigma - rho0;
        err[i] = absolute ? std::abs(e) : e;
    }
}

}  // namespace

Real jacobi_iteration(const Particles& pt, const PressureSystem& sys,
                      const Real* WCMPS_RESTRICT p_in, const CellListView& cells,
                      const CubicSpline2D& w, const Params& prm, const JacobiScratch& scratch,
                      Real* WCMPS_RESTRICT p_out) {
    validate(w, prm, kNeedMass | kNeedDt);
    displacement_sums(pt, p_in, cells, w, prm, scratch.sx, scratch.sy);
    jacobi_update(pt, sys, p_in, cells, w, prm, scratch, p_out);
    // Averaged over the particles with p > 0 (PySPH; method.md §5 step 8), relative to rho0.
    return average_over_compressed(pt.n, scratch.err, p_out, pt.kind) / prm.rho0;
}

SolveStats solve_pressure(const Particles& pt, const PressureSystem& sys, const CellListView& cells,
                          const CubicSpline2D& w, const Params& prm, const SolveControl& ctl,
                          const JacobiScratch& scratch, Real* p_tmp, Real* p) {
    const Index n = pt.n;
    const Real* kind = pt.kind;
    validate(w, prm, kNeedMass | kNeedDt);
    if (ctl.max_iter < 1) throw std::invalid_argument("iisph: max_iter must be >= 1");
    // §5 step 6: warm start p^0 = f p(t - dt), f = ctl.warm_start (0.5 in Ihmsen et al.);
    // boundary entries 0 (they mirror p_i).
    const Real f = ctl.warm_start;
#pragma omp parallel for default(none) firstprivate(n, kind, p, f) schedule(static)
    for (Index i = 0; i < n; ++i)
        p[i] = kind[i] == kFluid ? f * p[i] : Real(0);

    SolveStats st;
    Real* cur = p;
    Real* next = p_tmp;
    for (int l = 1;; ++l) {
        st.avg_density_error = jacobi_iteration(pt, sys, cur, cells, w, prm, scratch, next);
        std::swap(cur, next);
        st.iterations = l;
        if (ctl.between_iterations) ctl.between_iterations();
        // §5 step 8: stop when avg error <= eta and l >= min_iter, or when l = max_iter.
        if (l >= ctl.min_iter && st.avg_density_error <= ctl.eta) {
            st.converged = true;
            break;
        }
        if (l >= ctl.max_iter) break;
    }
    if (cur != p) {
#pragma omp parallel for default(none) firstprivate(n, cur, p) schedule(static)
        for (Index i = 0; i < n; ++i)
            p[i] = cur[i];
    }
    return st;
}

}  // namespace wcmps::kernels::iisph
