// SPDX-License-Identifier: MIT
#include "kernels/iisph.hpp"

#include "kernels/detail/iisph_checks.hpp"
#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/pressure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace wcmps::kernels::iisph {

using checks::average_over_compressed;
using checks::kNeedDt;
using checks::kNeedMass;
using checks::validate;

void boundary_volume(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                     const Real* WCMPS_RESTRICT kind, const CellListView& cells,
                     const CubicSpline2D& w, const Params& prm, Real* WCMPS_RESTRICT vb) {
    validate(w, prm, 0);
#pragma omp parallel for default(none) firstprivate(n, x, y, kind, cells, w, vb) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] == kFluid) {
            vb[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i];
        detail::Acc s;
        // §5 "Boundary": V_b = 1 / sum_{k boundary} W_bk, k = b included (W(0) > 0).
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real wij = w.masked(dx * dx + dy * dy);
                s.v[l] += kj != Real(kFluid) ? wij : Real(0);
            });
        vb[i] = Real(1) / s.sum();
    }
}

void density(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
             const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT vb,
             const CellListView& cells, const CubicSpline2D& w, const Params& prm,
             Real* WCMPS_RESTRICT rho) {
    validate(w, prm, kNeedMass);
    const Real m = prm.mass, rho0 = prm.rho0;
#pragma omp parallel for default(none) firstprivate(n, x, y, kind, vb, cells, w, m, rho0, rho) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            rho[i] = rho0;
            continue;
        }
        const Real xi = x[i], yi = y[i];
        detail::Acc s;
        // §5 step 1: rho_i = sum_j m W_ij + sum_b Psi_b W_ib, Psi_b = rho0 V_b; self included.
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real c = kj == Real(kFluid) ? m : rho0 * vb[j];
                s.v[l] += c * w.masked(dx * dx + dy * dy);
            });
        rho[i] = s.sum();
    }
}

void advection_terms(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                     const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                     const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT vb,
                     const Real* WCMPS_RESTRICT rho, const CellListView& cells,
                     const CubicSpline2D& w, const Params& prm, Real* WCMPS_RESTRICT dii_x,
                     Real* WCMPS_RESTRICT dii_y, Real* WCMPS_RESTRICT rho_adv) {
    validate(w, prm, kNeedMass | kNeedDt);
    const Real m = prm.mass, rho0 = prm.rho0, dt = prm.dt, kb = prm.boundary_force_factor;
#pragma omp parallel for default(none)                                                           \
    firstprivate(n, x, y, u, v, kind, vb, rho, cells, w, m, rho0, dt, dii_x, dii_y, rho_adv, kb) \
        schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            dii_x[i] = dii_y[i] = rho_adv[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i];
        detail::Acc gx, gy, div;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real rx = xi - x[j], ry = yi - y[j];  // r_i - r_j
                const Real f = w.grad_factor(rx * rx + ry * ry);
                const Real wx = f * rx, wy = f * ry;  // grad_i W_ij [1/m^3]
                // m for a fluid j, Psi_b = rho0 V_b for a boundary j (steps 4 and 5); d_ii
                // takes the boundary pressure factor of the pressure force (Params).
                const bool fl = kj == Real(kFluid);
                const Real c = fl ? m : rho0 * vb[j];
                const Real cd = fl ? m : kb * rho0 * vb[j];
                gx.v[l] += cd * wx;
                gy.v[l] += cd * wy;
                // v_j is v_j^adv for a fluid j and v_b for a boundary j.
                div.v[l] += c * ((ui - u[j]) * wx + (vi - v[j]) * wy);
            });
        const Real rhoi = rho[i];
        const Real k = -dt * dt / (rhoi * rhoi);
        dii_x[i] = k * gx.sum();  // §5 step 4
        dii_y[i] = k * gy.sum();
        rho_adv[i] = rhoi + dt * div.sum();  // §5 step 5
    }
}

void a_ii(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
          const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT vb,
          const Real* WCMPS_RESTRICT rho, const Real* WCMPS_RESTRICT dii_x,
          const Real* WCMPS_RESTRICT dii_y, const CellListView& cells, const CubicSpline2D& w,
          const Params& prm, Real* WCMPS_RESTRICT aii) {
    validate(w, prm, kNeedMass | kNeedDt);
    const Real m = prm.mass, rho0 = prm.rho0, dt = prm.dt;
#pragma omp parallel for default(none) firstprivate(n, x, y, kind, vb, rho, dii_x, dii_y, cells, \
                                                    w, m, rho0, dt, aii) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            aii[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], dxi = dii_x[i], dyi = dii_y[i];
        const Real rhoi = rho[i];
        const Real kji = dt * dt * m / (rhoi * rhoi);  // d_ji = kji grad W_ij (step 7)
        detail::Acc s;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real rx = xi - x[j], ry = yi - y[j];
                const Real f = w.grad_factor(rx * rx + ry * ry);
                const Real wx = f * rx, wy = f * ry;
                const bool fluid = kj == Real(kFluid);
                // §5 step 7: fluid j: m (d_ii - d_ji).grad W_ij; boundary b: Psi_b d_ii.grad W_ib
                // (PySPH form: the boundary does not move, no d_ji-like term).
                const Real dd = dxi * wx + dyi * wy;
                const Real dj = kji * (wx * wx + wy * wy);
                s.v[l] += fluid ? m * (dd - dj) : rho0 * vb[j] * dd;
            });
        aii[i] = s.sum();
    }
}

void pressure_acceleration(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                           const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT vb,
                           const Real* WCMPS_RESTRICT rho, const Real* WCMPS_RESTRICT p,
                           const CellListView& cells, const CubicSpline2D& w, const Params& prm,
                           Real* WCMPS_RESTRICT ax, Real* WCMPS_RESTRICT ay) {
    validate(w, prm, kNeedMass);
    const Real m = prm.mass, rho0 = prm.rho0, kb = prm.boundary_force_factor;
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, kind, vb, rho, p, cells, w, m, rho0, ax, ay, kb) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            ax[i] = ay[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], rhoi = rho[i];
        const Real qi = p[i] / (rhoi * rhoi);
        detail::Acc sx, sy;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real rx = xi - x[j], ry = yi - y[j];
                const Real f = w.grad_factor(rx * rx + ry * ry);
                const Real rj = rho[j];
                // §5 step 9: m (p_i/rho_i^2 + p_j/rho_j^2) for a fluid j, Psi_b p_i/rho_i^2 for a
                // boundary b (the boundary mirrors p_i).
                const Real c =
                    kj == Real(kFluid) ? m * (qi + p[j] / (rj * rj)) : kb * rho0 * vb[j] * qi;
                sx.v[l] += c * f * rx;
                sy.v[l] += c * f * ry;
            });
        ax[i] = -sx.sum();
        ay[i] = -sy.sum();
    }
}

void boundary_hydrostatic_acceleration(Index n, const Real* WCMPS_RESTRICT x,
                                       const Real* WCMPS_RESTRICT y,
                                       const Real* WCMPS_RESTRICT kind,
                                       const Real* WCMPS_RESTRICT vb,
                                       const Real* WCMPS_RESTRICT rho, const CellListView& cells,
                                       const CubicSpline2D& w, const Params& prm, Real g,
                                       Real* WCMPS_RESTRICT ax, Real* WCMPS_RESTRICT ay) {
    validate(w, prm, 0);
    const Real rho0 = prm.rho0, rg = prm.rho0 * g;
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, kind, vb, rho, cells, w, rho0, rg, ax, ay) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            ax[i] = ay[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i];
        detail::Acc gx, gy;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real rx = xi - x[j], ry = yi - y[j];  // ry = y_i - y_b
                const Real f = w.grad_factor(rx * rx + ry * ry);
                const Real c = kj == Real(kFluid) ? Real(0) : rho0 * vb[j] * rg * ry;
                gx.v[l] += c * f * rx;
                gy.v[l] += c * f * ry;
            });
        const Real k = Real(1) / (rho[i] * rho[i]);
        ax[i] = -k * gx.sum();
        ay[i] = -k * gy.sum();
    }
}

void xsph_velocity_change(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                          const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                          const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT rho,
                          const CellListView& cells, const CubicSpline2D& w, const Params& prm,
                          Real c, Real* WCMPS_RESTRICT du, Real* WCMPS_RESTRICT dv) {
    validate(w, prm, kNeedMass);
    const Real km = -c * prm.mass;
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, u, v, kind, rho, cells, w, km, du, dv) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            du[i] = dv[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i];
        detail::Acc sx, sy;
        detail::for_each_candidate(
            cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                const Real kj = kind[j];
                const Real dx = x[j] - xi, dy = y[j] - yi;
                // Fluid neighbours only (j = i adds 0): the walls act through the pressure.
                const Real q = kj == Real(kFluid) ? w.masked(dx * dx + dy * dy) / rho[j] : Real(0);
                sx.v[l] += (ui - u[j]) * q;
                sy.v[l] += (vi - v[j]) * q;
            });
        du[i] = km * sx.sum();
        dv[i] = km * sy.sum();
    }
}

void boundary_pressure(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                       const Real* WCMPS_RESTRICT kind, const CellListView& cells,
                       const CubicSpline2D& w, const Params& prm, Real g,
                       const Real* WCMPS_RESTRICT p, Real* WCMPS_RESTRICT p_out) {
    validate(w, prm, 0);
    // Every boundary particle, wall layer and dummies alike, clipped at 0.
    wall_pressure_from_fluid(n, x, y, p, kind, cells, w, prm.rho0 * g, Real(0), true, p_out);
}

void density_to_fields(Index n, const std::int32_t* kind, const Real* rho, Real rho0, Real n0,
                       Real beta, Real* nd, std::int32_t* surf) {
#pragma omp parallel for default(none) firstprivate(n, kind, rho, rho0, n0, beta, nd, surf) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        const bool fluid = kind[i] == kFluid;
        nd[i] = fluid ? n0 * rho[i] / rho0 : n0;
        surf[i] = (fluid && rho[i] < beta * rho0) ? 1 : 0;
    }
}

void add_to_fluid_velocity(Index n, const std::int32_t* kind, const Real* sx, const Real* sy,
                           Real f, Real* usw, Real* vsw) {
#pragma omp parallel for default(none) firstprivate(n, kind, sx, sy, usw, vsw, f) schedule(static)
    for (Index i = 0; i < n; ++i)
        if (kind[i] == kFluid) {
            usw[i] += f * sx[i];
            vsw[i] += f * sy[i];
        }
}

void symplectic_euler(Index n, const std::int32_t* kind, Real* x, Real* y, Real* u, Real* v,
                      const Real* xs, const Real* ys, const Real* us, const Real* vs,
                      const Real* axp, const Real* ayp, Real dt) {
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, u, v, xs, ys, us, vs, kind, axp, ayp, dt) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] == kFluid) {
            u[i] = us[i] + dt * axp[i];
            v[i] = vs[i] + dt * ayp[i];
            x[i] += dt * u[i];
            y[i] += dt * v[i];
        } else {
            x[i] = xs[i];
            y[i] = ys[i];
        }
    }
}

}  // namespace wcmps::kernels::iisph
