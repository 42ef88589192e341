// SPDX-License-Identifier: MIT
#include "kernels/integrate.hpp"

#include "engine/core/types.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::kernels {

Real predict(Index n, const PredictorFields& f, const PredictorParams& p) {
    Real* x = f.x;
    Real* y = f.y;
    Real* u = f.u;
    Real* v = f.v;
    const std::int32_t* kind = f.kind;
    const std::int32_t* body = f.body;
    const Real* nut = f.nut;
    const Real* lapu = f.lap_u;
    const Real* lapv = f.lap_v;
    const Real* dudx = f.dudx;
    const Real* dvdy = f.dvdy;
    const Real* axs = f.ax_sps;
    const Real* ays = f.ay_sps;
    const Real* axp = f.ax_p;
    const Real* ayp = f.ay_p;
    const Real* avx = f.av_x;
    const Real* avy = f.av_y;
    Real* xs = f.xs;
    Real* ys = f.ys;
    Real* us = f.us;
    Real* vs = f.vs;
    Real* div = f.div;
    const Real nu = p.nu, g = p.g, om = 1 - p.theta, dt = p.dt, vg = p.gate_v;
    const bool av = p.av;
    const Real av_coef = p.av_coef;
    Real disp2 = 0;
#pragma omp parallel for default(none)                                                             \
    shared(n, x, y, u, v, kind, body, nut, lapu, lapv, dudx, dvdy, axs, ays, axp, ayp, xs, ys, us, \
           vs, div, nu, g, om, dt, vg, av, av_coef, avx, avy) reduction(max                        \
                                                                        : disp2) schedule(static)
    for (Index i = 0; i < n; ++i) {
        div[i] = dudx[i] + dvdy[i];
        if (kind[i] == kFluid) {
            const Real nue = nu + nut[i];
            // u* = u^n + dt [ g + (nu + nu_t) lap u + 2 S.grad nu_t + (1 - theta) a_p^n ]
            us[i] = u[i] +
                    dt * (nue * lapu[i] + axs[i] + om * axp[i] + (av ? av_coef * avx[i] : Real(0)));
            vs[i] = v[i] + dt * (-g + nue * lapv[i] + ays[i] + om * ayp[i] +
                                 (av ? av_coef * avy[i] : Real(0)));
            xs[i] = x[i] + dt * us[i];
            ys[i] = y[i] + dt * vs[i];
            const Real ddx = xs[i] - x[i], ddy = ys[i] - y[i];
            disp2 = std::max(disp2, ddx * ddx + ddy * ddy);
        } else {
            // Walls and dummies: fixed, or moving with the gate (prescribed motion).
            const Real vb = body[i] == 1 ? vg : Real(0);
            us[i] = 0;
            vs[i] = vb;
            xs[i] = x[i];
            ys[i] = y[i] + dt * vb;
            u[i] = 0;
            v[i] = vb;
        }
    }
    return disp2;
}

Real correct(Index n, Real* x, Real* y, Real* u, Real* v, const std::int32_t* kind, const Real* xs,
             const Real* ys, const Real* us, const Real* vs, Real* axp, Real* ayp, Real rho0,
             Real theta, Real dt, Real& shift2) {
    const Real inv_rho = -1 / rho0, th = theta;
    Real d2b = 0, s2 = 0;
#pragma omp parallel for default(none)                                                          \
    shared(n, x, y, u, v, kind, xs, ys, us, vs, axp, ayp, inv_rho, th, dt) reduction(max        \
                                                                                     : d2b, s2) \
        schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] == kFluid) {
            axp[i] *= inv_rho;  // store the pressure acceleration -grad p / rho0
            ayp[i] *= inv_rho;
            u[i] = us[i] + th * dt * axp[i];
            v[i] = vs[i] + th * dt * ayp[i];
            const Real nx = x[i] + dt * u[i], ny = y[i] + dt * v[i];
            const Real ddx = nx - x[i], ddy = ny - y[i];
            d2b = std::max(d2b, ddx * ddx + ddy * ddy);
            const Real sx = nx - xs[i], sy = ny - ys[i];  // r^{n+1} - r*
            s2 = std::max(s2, sx * sx + sy * sy);
            x[i] = nx;
            y[i] = ny;
        } else {
            axp[i] = ayp[i] = 0;
            x[i] = xs[i];
            y[i] = ys[i];
        }
    }
    shift2 = s2;
    return d2b;
}

void apply_velocity_change(Index nt, const Index* tg, Real* x, Real* y, Real* u, Real* v,
                           const Real* du, const Real* dv, Real dt) {
#pragma omp parallel for default(none) shared(nt, tg, x, y, u, v, du, dv, dt) schedule(static)
    for (Index k = 0; k < nt; ++k) {
        const Index i = tg[k];
        u[i] += du[i];
        v[i] += dv[i];
        x[i] += dt * du[i];
        y[i] += dt * dv[i];
    }
}

void apply_velocity_change_fluid(Index n, const std::int32_t* kind, Real* x, Real* y, Real* u,
                                 Real* v, const Real* du, const Real* dv, Real dt) {
#pragma omp parallel for default(none) shared(n, kind, x, y, u, v, du, dv, dt) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        u[i] += du[i];
        v[i] += dv[i];
        x[i] += dt * du[i];
        y[i] += dt * dv[i];
    }
}

void shift(Index n, const ShiftFields& f, Real coefficient, Real l0, Real n0, Real dt) {
    Real* x = f.x;
    Real* y = f.y;
    Real* u = f.u;
    Real* v = f.v;
    Real* nc = f.nc;
    const Real* gnx = f.gnx;
    const Real* gny = f.gny;
    const Real* nd = f.n;
    const Real* dudx = f.dudx;
    const Real* shear = f.shear;
    const Real* dvdy = f.dvdy;
    const std::int32_t* kind = f.kind;
    const Real a = coefficient * l0 * dt / n0, cap = Real(0.05) * l0;
    const Real near = Real(0.98) * n0;
    const bool cont = nc != nullptr;
#pragma omp parallel for default(none) firstprivate( \
    n, x, y, u, v, nc, gnx, gny, nd, dudx, shear, dvdy, kind, a, cap, near, cont) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        const Real speed = std::sqrt(u[i] * u[i] + v[i] * v[i]);
        Real sx = -a * speed * gnx[i], sy = -a * speed * gny[i];
        if (nd[i] < near) {
            const Real g = std::sqrt(gnx[i] * gnx[i] + gny[i] * gny[i]);
            if (g > 0) {
                const Real ex = gnx[i] / g, ey = gny[i] / g, dot = sx * ex + sy * ey;
                sx -= dot * ex;
                sy -= dot * ey;
            }
        }
        const Real len = std::sqrt(sx * sx + sy * sy);
        if (len > cap) {
            sx *= cap / len;
            sy *= cap / len;
        }
        // Taylor correction with grad u of the predictor (dv/dx ~ du/dy is not kept: the shear
        // rate is split evenly).
        u[i] += dudx[i] * sx + Real(0.5) * shear[i] * sy;
        v[i] += Real(0.5) * shear[i] * sx + dvdy[i] * sy;
        if (cont) nc[i] += gnx[i] * sx + gny[i] * sy;
        x[i] += sx;
        y[i] += sy;
    }
}

void continuity_update(Index n, const std::int32_t* kind, const Real* nc, const Real* dv,
                       const Real* ds, const Real* nsum, Real coef, Real coef_w, Real n_surf,
                       Real n0, bool walls, Real dt, Real* ncs) {
#pragma omp parallel for default(none) firstprivate(n, kind, nc, ncs, dv, ds, coef, coef_w, dt, \
                                                    nsum, n_surf, n0, walls) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (walls && kind[i] == kWall) {
            ncs[i] = nc[i] + dt * (dv[i] + coef_w * ds[i]);
        } else if (kind[i] != kFluid) {
            ncs[i] = 0;
        } else if (nsum[i] < n_surf) {
            ncs[i] = n0;
        } else {
            ncs[i] = nc[i] + dt * (dv[i] + coef * ds[i]);
        }
    }
}

void apply_corrective_matrix(Index n, const std::int32_t* kind, const std::int32_t* surf,
                             const Real* mxx, const Real* mxy, const Real* myy, Real det_min,
                             Real* axp, Real* ayp) {
    // Explicit fma: a loop that vectorises has a scalar remainder, and where the compiler
    // contracts a*b - c*d differently in the two, a particle's result would depend on where the
    // thread's chunk ends (1 against 2 threads differed here).
#pragma omp parallel for default(none) \
    firstprivate(n, kind, surf, mxx, mxy, myy, axp, ayp, det_min) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid || surf[i]) continue;
        const Real det = std::fma(mxx[i], myy[i], -(mxy[i] * mxy[i]));
        if (!(det > det_min)) continue;
        const Real gx = axp[i], gy = ayp[i];
        axp[i] = std::fma(myy[i], gx, -(mxy[i] * gy)) / (det * kDim);
        ayp[i] = std::fma(mxx[i], gy, -(mxy[i] * gx)) / (det * kDim);
    }
}

void free_surface_flags(Index n, const std::int32_t* kind, const Real* nd, Real n_surf,
                        std::int32_t* surf) {
#pragma omp parallel for default(none) firstprivate(n, kind, nd, surf, n_surf) schedule(static)
    for (Index i = 0; i < n; ++i)
        surf[i] = (kind[i] != kDummy && nd[i] < n_surf) ? 1 : 0;
}

Real max_value(Index n, const Real* a) {
    Real m = 0;
#pragma omp parallel for default(none) shared(n, a) reduction(max : m) schedule(static)
    for (Index i = 0; i < n; ++i)
        m = std::max(m, a[i]);
    return m;
}

Real max_fluid_value(Index n, const std::int32_t* kind, const Real* a) {
    Real m = 0;
#pragma omp parallel for default(none) shared(n, kind, a) reduction(max : m) schedule(static)
    for (Index i = 0; i < n; ++i)
        if (kind[i] == kFluid) m = std::max(m, a[i]);
    return m;
}

void invert_ids(Index n, const std::int32_t* id, Index* index_of_id) {
#pragma omp parallel for default(none) shared(n, id, index_of_id) schedule(static)
    for (Index i = 0; i < n; ++i)
        index_of_id[static_cast<std::size_t>(id[i])] = i;
}

}  // namespace wcmps::kernels
