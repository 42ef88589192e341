// SPDX-License-Identifier: MIT
/// \file
/// \brief The IISPH time step (Ihmsen et al. 2014; method.md §5) on the particles, walls, cell
/// list and probes of the MPS methods: the wall and dummy layers are Akinci boundary particles.
#include "engine/simulation.hpp"
#include "engine/step_internal.hpp"
#include "engine/stop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace wcmps {

namespace {

/// Number density and free-surface flag of the fluid from the SPH density, so that the checks,
/// the snapshots and the statistics read the same fields for every method: N = n0 rho / rho0.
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

}  // namespace

void Simulation::boundary_volumes(Real* vb) {
    const Implicit& im = *implicit_;
    const Index n = store_.size();
    if (cfg_.iisph.lattice_volume) {
        // The walls here are several lattice layers that continue the fluid lattice, so each
        // boundary particle stands for the volume of a fluid particle, m / rho0: the initial
        // lattice then has rho = rho0 next to a wall and in a corner. Akinci's
        // 1 / sum_b W_bk (below) is made for a single layer: on the first of several layers it
        // misses the fluid side and comes out up to twice too large (fluid next to the floor
        // 3 % too dense, 4.5 % in a corner, at h = l0).
        const std::int32_t* kind = store_.data(IntField::Kind);
        const Real v = im.iisph.mass / cfg_.rho0;
        for (Index i = 0; i < n; ++i)
            vb[i] = kind[i] == kFluid ? Real(0) : v;
        return;
    }
    kernels::iisph::boundary_volume(n, store_.data(RealField::X), store_.data(RealField::Y),
                                    store_.data(RealField::KindR), cells_.view(), im.spline,
                                    im.iisph, vb);
}

void Simulation::init_iisph() {
    Implicit& im = *implicit_;
    const Index n = store_.size();
    const Real* x = store_.data(RealField::X);
    const Real* y = store_.data(RealField::Y);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const Real* kr = store_.data(RealField::KindR);  // the kinds as Real (kernels/kinds.hpp)
    Real* vb = store_.data(RealField::Vb);
    Real* rho = store_.data(RealField::Rho);
    boundary_volumes(vb);
    kernels::iisph::density(n, x, y, kr, vb, cells_.view(), im.spline, im.iisph, rho);
    density_to_fields(n, kind, rho, cfg_.rho0, d_.n0, cfg_.mps.beta, store_.data(RealField::N),
                      store_.data(IntField::Surface));
    hydrostatic_guess();
}

bool Simulation::step_iisph(Real dt, int attempt) {
    // ---- §5 steps 2-3: sort at r^n, non-pressure accelerations, v_adv (in Us, Vs) ----
    // Every IISPH pass is at r^n, so the cell list of the sort serves the whole step (the
    // predicted positions of predict() are not used for the fluid).
    predict(dt, w_, Real(1));
    poll("the predictor");
    Implicit& im = *implicit_;
    kernels::iisph::Params& prm = im.iisph;
    prm.dt = dt;
    const Index n = store_.size();
    Real* x = store_.data(RealField::X);
    Real* y = store_.data(RealField::Y);
    Real* u = store_.data(RealField::U);
    Real* v = store_.data(RealField::V);
    const Real* xs = store_.data(RealField::Xs);
    const Real* ys = store_.data(RealField::Ys);
    const Real* us = store_.data(RealField::Us);
    const Real* vs = store_.data(RealField::Vs);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const Real* kr = store_.data(RealField::KindR);  // the kinds as Real (kernels/kinds.hpp)
    Real* vb = store_.data(RealField::Vb);
    Real* rho = store_.data(RealField::Rho);
    Real* diix = store_.data(RealField::DiiX);
    Real* diiy = store_.data(RealField::DiiY);
    Real* rho_adv = store_.data(RealField::RhoAdv);
    Real* aii = store_.data(RealField::Aii);
    Real* p = store_.data(RealField::P);
    Real* ptmp = store_.data(RealField::PTmp);
    Real* axp = store_.data(RealField::AxP);
    Real* ayp = store_.data(RealField::AyP);
    const CellListView cl = cells_.view();
    const kernels::iisph::CubicSpline2D& w = im.spline;
    const std::int32_t* id = store_.data(IntField::Id);
    if (attempt == 0) {
        // The warm start of a retry must be that of the first attempt (the solve overwrites p).
        retry_id_.assign(id, id + n);
        retry_p_.assign(p, p + n);
    } else {
        // The failed attempt moved no particle, and the sort of predict() is a stable counting
        // sort by cell, so the order is that of the first attempt.
        if (!std::equal(id, id + n, retry_id_.begin(), retry_id_.end()))
            throw std::logic_error("IISPH retry: the particle order changed between attempts");
        std::copy(retry_p_.begin(), retry_p_.end(), p);
    }

    // ---- Steps 1, 4, 5, 7: V_b (every step: the gate moves), rho, d_ii, rho_adv, a_ii ----
    {
        ScopedTimer tm(times_.iisph_setup);
        boundary_volumes(vb);
        kernels::iisph::density(n, x, y, kr, vb, cl, w, prm, rho);
        // Non-pressure terms that need rho (§5 step 2) go into v_adv: v_adv += f (ax, ay).
        Real* sx = store_.data(RealField::JSx);  // scratch until the Jacobi iteration
        Real* sy = store_.data(RealField::JSy);
        Real* usw = store_.data(RealField::Us);
        Real* vsw = store_.data(RealField::Vs);
        const auto add_to_v_adv = [&](Real f) {
#pragma omp parallel for default(none) firstprivate(n, kind, sx, sy, usw, vsw, f) schedule(static)
            for (Index i = 0; i < n; ++i)
                if (kind[i] == kFluid) {
                    usw[i] += f * sx[i];
                    vsw[i] += f * sy[i];
                }
        };
        if (prm.boundary_force_factor == 2) {
            // The hydrostatic part of the mirrored boundary pressure [m/s^2].
            kernels::iisph::boundary_hydrostatic_acceleration(n, x, y, kr, vb, rho, cl, w, prm,
                                                              cfg_.g, sx, sy);
            add_to_v_adv(dt);
        }
        if (cfg_.iisph.xsph > 0) {
            // XSPH viscosity from u^n, a velocity change [m/s].
            kernels::iisph::xsph_velocity_change(n, x, y, u, v, kr, rho, cl, w, prm,
                                                 cfg_.iisph.xsph, sx, sy);
            add_to_v_adv(Real(1));
        }
        kernels::iisph::advection_terms(n, x, y, us, vs, kr, vb, rho, cl, w, prm, diix, diiy,
                                        rho_adv);
        kernels::iisph::a_ii(n, x, y, kr, vb, rho, diix, diiy, cl, w, prm, aii);
    }
    // ---- Steps 6, 8: relaxed Jacobi from the warm start 0.5 p(t - dt) ----
    kernels::iisph::SolveStats st;
    {
        ScopedTimer tm(times_.iisph_solve);
        const kernels::iisph::JacobiScratch scratch{
            store_.data(RealField::JSx), store_.data(RealField::JSy), store_.data(RealField::JErr)};
        kernels::iisph::SolveControl control = im.control;
        if (interruptible_) control.between_iterations = [] { poll_stop("the IISPH iteration"); };
        st = kernels::iisph::solve_pressure(n, x, y, kr, vb, rho, diix, diiy, rho_adv, aii, cl, w,
                                            prm, control, scratch, ptmp, p);
    }
    ++solver_.solves;
    solver_.iterations += st.iterations;
    solver_.max_iterations = std::max(solver_.max_iterations, st.iterations);
    solver_.last_residual = st.avg_density_error;
    solver_.max_residual = std::max(solver_.max_residual, double(st.avg_density_error));
    solver_.not_converged += st.converged ? 0 : 1;
    if (!st.converged && st.avg_density_error > 10 * cfg_.iisph.eta) {
        // A step that ends at the cap with an error ten times the tolerance is not a slow
        // convergence but a diverging or stalled iteration (time step too large): redo it
        // with half the step (Simulation::step), or stop after iisph.retries halvings.
        if (attempt < cfg_.iisph.retries) return false;
        std::ostringstream os;
        os << "IISPH pressure iteration stopped at iisph.max_iterations = "
           << cfg_.iisph.max_iterations << " with an average density error of "
           << 100 * st.avg_density_error
           << " % (more than 10 x iisph.eta = " << 100 * cfg_.iisph.eta << " %)";
        if (cfg_.iisph.retries > 0)
            os << ", also with the time step halved " << cfg_.iisph.retries << " times (dt = " << dt
               << " s)";
        raise_failure("solver", -1, os.str(), "lower time.courant or raise iisph.max_iterations");
    }
    // ---- Step 9: pressure acceleration; step 10: symplectic Euler ----
    {
        ScopedTimer tm(times_.gradient);
        kernels::iisph::pressure_acceleration(n, x, y, kr, vb, rho, p, cl, w, prm, axp, ayp);
        // Boundary pressures for the wall probes and the output, at r^n where the cell list is.
        kernels::iisph::boundary_pressure(n, x, y, kr, cl, w, prm, cfg_.g, p, ptmp);
        std::copy(ptmp, ptmp + n, p);
    }
    {
        ScopedTimer tm(times_.corrector);
#pragma omp parallel for default(none) \
    firstprivate(n, x, y, u, v, xs, ys, us, vs, kind, axp, ayp, dt) schedule(static)
        for (Index i = 0; i < n; ++i) {
            if (kind[i] == kFluid) {
                u[i] = us[i] + dt * axp[i];
                v[i] = vs[i] + dt * ayp[i];
                x[i] += dt * u[i];
                y[i] += dt * v[i];
            } else {
                // Boundary particles: fixed, or with the gate (predict() set u, v and r*).
                x[i] = xs[i];
                y[i] = ys[i];
            }
        }
    }
    // Diagnostics in the fields every method shares.
    density_to_fields(n, kind, rho, cfg_.rho0, d_.n0, cfg_.mps.beta, store_.data(RealField::N),
                      store_.data(IntField::Surface));
    return true;
}

}  // namespace wcmps
