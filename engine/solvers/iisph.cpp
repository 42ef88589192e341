// SPDX-License-Identifier: MIT
#include "engine/solvers/iisph.hpp"

#include "engine/solvers/stages.hpp"
#include "engine/stop.hpp"
#include "kernels/lattice.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace wcmps {

Iisph::Iisph(const CaseConfig& cfg, Derived& d)
    : w_(2 * cfg.iisph.h * cfg.spacing), spline_(cfg.iisph.h * cfg.spacing) {
    // The viscous Laplacian (the MPS one, shared by the methods) uses re = 2h so that the one
    // cell list serves both.
    const auto lat = kernels::square_lattice_constants(w_, d.l0);
    set_lattice_constants(d, w_.re, lat, lat);
    const Real h = cfg.iisph.h * d.l0;
    prm_.rho0 = cfg.rho0;
    prm_.mass = kernels::iisph::calibrated_mass(h, d.l0, cfg.rho0);  // method.md §5
    prm_.omega = cfg.iisph.omega;
    prm_.boundary_force_factor = cfg.iisph.lattice_volume ? 2 : 1;
    prm_.absolute_error = cfg.iisph.absolute_error;
    control_.eta = cfg.iisph.eta;
    control_.min_iter = cfg.iisph.min_iterations;
    control_.warm_start = cfg.iisph.warm_start;
    control_.max_iter = cfg.iisph.max_iterations;
}

void Iisph::start(StepState& s) {
    prm_.cell_size = s.d.cell_size;
    ParticleStore& st = s.store;
    Real* vb = st.data(RealField::Vb);
    boundary_volumes(s, vb);
    kernels::iisph::density(st.size(), st.data(RealField::X), st.data(RealField::Y),
                            st.data(RealField::KindR), vb, s.cells.view(), spline_, prm_,
                            st.data(RealField::Rho));
    density_fields(s);
    stages::hydrostatic_guess(s);
}

Real Iisph::step(StepState& s, Real dt) {
    int n_attempt = 0;
    while (!attempt(s, dt, n_attempt)) {
        ++n_attempt;
        ++s.solver.retries;
        dt *= Real(0.5);
        s.dt_scale *= Real(0.5);
    }
    if (n_attempt == 0) s.dt_scale = std::min(Real(1), s.dt_scale * Real(1.25));
    return dt;
}

bool Iisph::attempt(StepState& s, Real dt, int attempt) {
    // Steps 2-3: sort at r^n, non-pressure accelerations, v_adv (in Us, Vs). Every IISPH pass
    // is at r^n, so the cell list of the sort serves the whole step (the predicted positions
    // are not used for the fluid; the boundary's r* is its prescribed motion).
    stages::predict(s, dt, w_, Real(1));
    s.poll("the predictor");
    prm_.dt = dt;
    keep_or_restore_warm_start(s, attempt);
    set_up(s, dt);
    if (!solve(s, dt, attempt)) return false;
    advance(s, dt);
    density_fields(s);  // diagnostics in the fields every method shares
    return true;
}

void Iisph::keep_or_restore_warm_start(StepState& s, int attempt) {
    const Index n = s.store.size();
    const std::int32_t* id = s.store.data(IntField::Id);
    Real* p = s.store.data(RealField::P);
    if (attempt == 0) {
        retry_id_.assign(id, id + n);
        retry_p_.assign(p, p + n);
        return;
    }
    // The failed attempt moved no particle, and the sort of the predictor is a stable counting
    // sort by cell, so the order is that of the first attempt.
    if (!std::equal(id, id + n, retry_id_.begin(), retry_id_.end()))
        throw std::logic_error("IISPH retry: the particle order changed between attempts");
    std::copy(retry_p_.begin(), retry_p_.end(), p);
}

void Iisph::set_up(StepState& s, Real dt) {
    ScopedTimer tm(s.times.iisph_setup);
    ParticleStore& st = s.store;
    const Index n = st.size();
    const Real* x = st.data(RealField::X);
    const Real* y = st.data(RealField::Y);
    const Real* kr = st.data(RealField::KindR);  // the kinds as Real (kernels/kinds.hpp)
    const std::int32_t* kind = st.data(IntField::Kind);
    Real* vb = st.data(RealField::Vb);
    Real* rho = st.data(RealField::Rho);
    Real* us = st.data(RealField::Us);
    Real* vs = st.data(RealField::Vs);
    const CellListView cl = s.cells.view();
    boundary_volumes(s, vb);
    kernels::iisph::density(n, x, y, kr, vb, cl, spline_, prm_, rho);
    // Non-pressure terms that need rho (step 2) go into v_adv: v_adv += f (ax, ay).
    Real* sx = st.data(RealField::JSx);  // scratch until the Jacobi iteration
    Real* sy = st.data(RealField::JSy);
    if (prm_.boundary_force_factor == 2) {
        // The hydrostatic part of the mirrored boundary pressure [m/s^2].
        kernels::iisph::boundary_hydrostatic_acceleration(n, x, y, kr, vb, rho, cl, spline_, prm_,
                                                          s.cfg.g, sx, sy);
        kernels::iisph::add_to_fluid_velocity(n, kind, sx, sy, dt, us, vs);
    }
    if (s.cfg.iisph.xsph > 0) {
        // XSPH viscosity from u^n, a velocity change [m/s].
        kernels::iisph::xsph_velocity_change(n, x, y, st.data(RealField::U), st.data(RealField::V),
                                             kr, rho, cl, spline_, prm_, s.cfg.iisph.xsph, sx, sy);
        kernels::iisph::add_to_fluid_velocity(n, kind, sx, sy, Real(1), us, vs);
    }
    Real* diix = st.data(RealField::DiiX);
    Real* diiy = st.data(RealField::DiiY);
    kernels::iisph::advection_terms(n, x, y, us, vs, kr, vb, rho, cl, spline_, prm_, diix, diiy,
                                    st.data(RealField::RhoAdv));
    kernels::iisph::a_ii(n, x, y, kr, vb, rho, diix, diiy, cl, spline_, prm_,
                         st.data(RealField::Aii));
}

bool Iisph::solve(StepState& s, Real dt, int attempt) {
    ParticleStore& st = s.store;
    kernels::iisph::SolveStats r;
    {
        ScopedTimer tm(s.times.iisph_solve);
        const kernels::iisph::JacobiScratch scratch{
            st.data(RealField::JSx), st.data(RealField::JSy), st.data(RealField::JErr)};
        kernels::iisph::SolveControl control = control_;
        if (s.interruptible) control.between_iterations = [] { poll_stop("the IISPH iteration"); };
        const kernels::iisph::Particles pt{st.size(),
                                           st.data(RealField::X),
                                           st.data(RealField::Y),
                                           st.data(RealField::KindR),
                                           st.data(RealField::Vb),
                                           st.data(RealField::Rho)};
        const kernels::iisph::PressureSystem sys{st.data(RealField::DiiX), st.data(RealField::DiiY),
                                                 st.data(RealField::RhoAdv),
                                                 st.data(RealField::Aii)};
        r = kernels::iisph::solve_pressure(pt, sys, s.cells.view(), spline_, prm_, control, scratch,
                                           st.data(RealField::PTmp), st.data(RealField::P));
    }
    SolverStats& stats = s.solver;
    ++stats.solves;
    stats.iterations += r.iterations;
    stats.max_iterations = std::max(stats.max_iterations, r.iterations);
    stats.last_residual = r.avg_density_error;
    stats.max_residual = std::max(stats.max_residual, double(r.avg_density_error));
    stats.not_converged += r.converged ? 0 : 1;
    const IisphConfig& c = s.cfg.iisph;
    if (r.converged || r.avg_density_error <= 10 * c.eta) return true;
    // A step that ends at the cap with an error ten times the tolerance is not a slow
    // convergence but a diverging or stalled iteration (time step too large): redo it with half
    // the step, or stop after iisph.retries halvings.
    if (attempt < c.retries) return false;
    std::ostringstream os;
    os << "IISPH pressure iteration stopped at iisph.max_iterations = " << c.max_iterations
       << " with an average density error of " << 100 * r.avg_density_error
       << " % (more than 10 x iisph.eta = " << 100 * c.eta << " %)";
    if (c.retries > 0)
        os << ", also with the time step halved " << c.retries << " times (dt = " << dt << " s)";
    s.raise_failure("solver", -1, os.str(), "lower time.courant or raise iisph.max_iterations");
}

void Iisph::advance(StepState& s, Real dt) {
    ParticleStore& st = s.store;
    const Index n = st.size();
    Real* x = st.data(RealField::X);
    Real* y = st.data(RealField::Y);
    const Real* kr = st.data(RealField::KindR);
    Real* p = st.data(RealField::P);
    Real* ptmp = st.data(RealField::PTmp);
    Real* axp = st.data(RealField::AxP);
    Real* ayp = st.data(RealField::AyP);
    const CellListView cl = s.cells.view();
    {
        ScopedTimer tm(s.times.gradient);
        kernels::iisph::pressure_acceleration(n, x, y, kr, st.data(RealField::Vb),
                                              st.data(RealField::Rho), p, cl, spline_, prm_, axp,
                                              ayp);
        // Boundary pressures for the wall probes and the output, at r^n where the cell list is.
        kernels::iisph::boundary_pressure(n, x, y, kr, cl, spline_, prm_, s.cfg.g, p, ptmp);
        std::copy(ptmp, ptmp + n, p);
    }
    ScopedTimer tm(s.times.corrector);
    kernels::iisph::symplectic_euler(n, st.data(IntField::Kind), x, y, st.data(RealField::U),
                                     st.data(RealField::V), st.data(RealField::Xs),
                                     st.data(RealField::Ys), st.data(RealField::Us),
                                     st.data(RealField::Vs), axp, ayp, dt);
}

void Iisph::boundary_volumes(StepState& s, Real* vb) const {
    const ParticleStore& st = s.store;
    const Index n = st.size();
    if (s.cfg.iisph.lattice_volume) {
        // The walls here are several lattice layers that continue the fluid lattice, so each
        // boundary particle stands for the volume of a fluid particle, m / rho0: the initial
        // lattice then has rho = rho0 next to a wall and in a corner. Akinci's 1 / sum_b W_bk
        // is made for a single layer: on the first of several layers it misses the fluid side
        // and comes out up to twice too large (fluid next to the floor 3 % too dense, 4.5 % in
        // a corner, at h = l0).
        const std::int32_t* kind = st.data(IntField::Kind);
        const Real v = prm_.mass / s.cfg.rho0;
        for (Index i = 0; i < n; ++i)
            vb[i] = kind[i] == kFluid ? Real(0) : v;
        return;
    }
    kernels::iisph::boundary_volume(n, st.data(RealField::X), st.data(RealField::Y),
                                    st.data(RealField::KindR), s.cells.view(), spline_, prm_, vb);
}

void Iisph::density_fields(StepState& s) const {
    ParticleStore& st = s.store;
    kernels::iisph::density_to_fields(st.size(), st.data(IntField::Kind), st.data(RealField::Rho),
                                      s.cfg.rho0, s.d.n0, s.cfg.mps.beta, st.data(RealField::N),
                                      st.data(IntField::Surface));
}

}  // namespace wcmps
