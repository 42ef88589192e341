// SPDX-License-Identifier: MIT
#include "engine/solvers/wcmps.hpp"

#include "engine/solvers/stages.hpp"
#include "kernels/collision.hpp"
#include "kernels/integrate.hpp"
#include "kernels/lattice.hpp"
#include "kernels/number_density.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wcmps {

Wcmps::Wcmps(const CaseConfig& cfg, Derived& d) : w_(cfg.mps.re * cfg.spacing) {
    const auto lat = kernels::square_lattice_constants(w_, d.l0);
    set_lattice_constants(d, w_.re, lat, lat);
}

void Wcmps::start(StepState& s) {
    eos_.rho0 = s.cfg.rho0;
    eos_.c0 = s.d.c0;
    eos_.gamma = s.cfg.gamma;
    eos_.n0 = s.d.n0;
    eos_.beta = s.cfg.mps.beta;
    eos_.clip_negative = s.cfg.mps.clip_negative;
    eos_.walls_continuity = s.cfg.remedies.pnd_walls;  // the loader requires the continuity PND
    // Initial pressure: from the lattice number density (zero inside, as the lattice is n0).
    const Real* x = s.store.data(RealField::X);
    const Real* y = s.store.data(RealField::Y);
    kernels::number_density(s.store.size(), x, y, s.cells.view(), w_, s.store.data(RealField::N));
    if (s.cfg.remedies.pnd_continuity) start_continuity_pnd(s);
    pressure(s, x, y);
}

Real Wcmps::step(StepState& s, Real dt) {
    const RemediesConfig& rm = s.cfg.remedies;
    const Real disp2 = stages::predict(s, dt, w_, s.cfg.mps.theta);
    s.poll("the predictor");
    {
        ScopedTimer tm(s.times.sort);
        s.resort_if_moved(disp2, RealField::Xs, RealField::Ys);
    }
    number_density(s);
    if (rm.pnd_continuity) continuity_pnd(s, dt);
    s.poll("the number density");
    {
        ScopedTimer tm(s.times.eos);
        pressure(s, s.store.data(RealField::Xs), s.store.data(RealField::Ys));
    }
    s.poll("the equation of state");
    stages::pressure_gradient(s, w_);
    Real shift2 = 0;
    const Real disp2b = stages::correct(s, dt, s.cfg.mps.theta, shift2);
    collision(s, dt, disp2b, shift2);
    if (rm.pnd_continuity) {
        const Real* ncs = s.store.data(RealField::NCs);
        std::copy(ncs, ncs + s.store.size(), s.store.data(RealField::NC));
    }
    if (rm.shifting > 0) shift(s, dt);
    return dt;
}

void Wcmps::number_density(StepState& s) {
    ScopedTimer tm(s.times.density);
    const RemediesConfig& rm = s.cfg.remedies;
    ParticleStore& st = s.store;
    const Index n = st.size();
    const Real* xs = st.data(RealField::Xs);
    const Real* ys = st.data(RealField::Ys);
    const Real* us = st.data(RealField::Us);
    const Real* vs = st.data(RealField::Vs);
    Real* nd = st.data(RealField::N);
    const CellListView cl = s.cells.view();
    if (!(rm.pnd_continuity || rm.shifting > 0 || rm.corrected_gradient)) {
        if (s.cfg.precision == kernels::Precision::Single)
            kernels::number_density_single(n, xs, ys, cl, w_, nd);
        else
            kernels::number_density(n, xs, ys, cl, w_, nd);
        return;
    }
    kernels::DensityMoments mo{st.data(RealField::GnX), st.data(RealField::GnY),
                               st.data(RealField::Mxx), st.data(RealField::Mxy),
                               st.data(RealField::Myy), 1 / s.d.n0};
    mo.precision = s.cfg.precision;
    if (rm.pnd_continuity) {
        mo.u = us;
        mo.v = vs;
        mo.rate = st.data(RealField::DivS);
    }
    kernels::number_density_moments(n, xs, ys, st.data(IntField::Kind), cl, w_, nd, mo);
    if (!rm.pnd_walls) return;
    const Real* kr = st.data(RealField::KindR);
    const Real* nc = st.data(RealField::NC);
    Real* lgx = nullptr;
    Real* lgy = nullptr;
    if (rm.pnd_diffusion_gradient && rm.pnd_diffusion > 0) {
        // Again at r*: the sort since the predictor does not carry scratch fields.
        lgx = st.data(RealField::GncX);
        lgy = st.data(RealField::GncY);
        kernels::renormalised_gradient(n, xs, ys, kr, nc, cl, w_, Real(kWall), s.d.n0, lgx, lgy);
    }
    kernels::wall_pnd_rate_and_diffusion(n, xs, ys, us, vs, kr, nc, cl, w_, s.d.hydro_pnd, lgx, lgy,
                                         st.data(RealField::DivS), st.data(RealField::Dsum));
}

void Wcmps::continuity_pnd(StepState& s, Real dt) {
    const RemediesConfig& rm = s.cfg.remedies;
    const Derived& d = s.d;
    ParticleStore& st = s.store;
    // delta l0 c0 2d/(lambda n0) of the fluid, and the wall layer's own delta
    // (remedies.pnd_diffusion_walls: the sensors read it).
    const Real coef = rm.pnd_diffusion > 0 ? rm.pnd_diffusion * d.l0 * d.c0 * d.lap_coef : 0;
    const Real coef_w =
        rm.pnd_diffusion > 0 ? rm.pnd_diffusion_walls * d.l0 * d.c0 * d.lap_coef : 0;
    // A free-surface particle (summation n* < beta n0) is at the reference density: its
    // continuity PND is reset to n0, which keeps the cut support from accumulating error.
    kernels::continuity_update(st.size(), st.data(IntField::Kind), st.data(RealField::NC),
                               st.data(RealField::DivS), st.data(RealField::Dsum),
                               st.data(RealField::N), coef, coef_w, s.cfg.mps.beta * d.n0, d.n0,
                               rm.pnd_walls, dt, st.data(RealField::NCs));
}

void Wcmps::pressure(StepState& s, const Real* xs, const Real* ys) {
    const RemediesConfig& rm = s.cfg.remedies;
    ParticleStore& st = s.store;
    const Index n = st.size();
    kernels::equation_of_state(n, st.data(RealField::N), st.data(IntField::Kind), eos_,
                               st.data(RealField::P), st.data(IntField::Surface),
                               rm.pnd_continuity ? st.data(RealField::NCs) : nullptr);
    const Real p_floor = eos_.clip_negative ? Real(0) : -std::numeric_limits<Real>::infinity();
    Real* p = st.data(RealField::P);
    Real* tmp = st.data(RealField::PMin);  // scratch until the gradient pass
    if (rm.bulk_viscosity > 0 && s.steps > 0) {
        // <div u>_i at r^n from u^n, computed in the predictor's pass (one step of lag).
        const Real coef = s.cfg.rho0 * rm.bulk_viscosity * s.d.l0 * s.d.c0;
        kernels::bulk_viscous_pressure(n, st.data(IntField::Kind), st.data(IntField::Surface),
                                       st.data(RealField::DivU), coef, p_floor, p);
    }
    if (rm.pressure_smoothing > 0 && s.steps > 0) {
        // At r* (xs, ys), with the cell list of the step; the result replaces p.
        kernels::pressure_smoothing(n, xs, ys, p, st.data(RealField::KindR),
                                    st.data(IntField::Surface), s.cells.view(), w_,
                                    rm.pressure_smoothing, s.cfg.rho0 * s.cfg.g, tmp);
        std::copy(tmp, tmp + n, p);
    }
    if (rm.wall_pressure_fluid) {
        // The wall layer takes the fluid's pressure (remedies.wall_pressure = "fluid"), before
        // the dummies copy it. At r*, with the cell list of the step.
        kernels::wall_pressure_from_fluid(n, xs, ys, p, st.data(RealField::KindR), s.cells.view(),
                                          w_, s.cfg.rho0 * s.cfg.g, p_floor, false, tmp);
        std::copy(tmp, tmp + n, p);
    }
    stages::dummy_pressure_from_walls(s, ys);
}

void Wcmps::collision(StepState& s, Real dt, Real disp2b, Real shift2) {
    const RemediesConfig& rm = s.cfg.remedies;
    if (!(rm.dpc > 0)) {
        if (s.cfg.mps.collision) stages::collide(s, dt, disp2b, shift2);
        return;
    }
    // The DPC in place of the fixed-restitution collision: every fluid particle, pairs closer
    // than remedies.dpc_distance.
    ScopedTimer tm(s.times.collision);
    s.resort_if_moved(disp2b, RealField::X, RealField::Y);
    ParticleStore& st = s.store;
    const Index n = st.size();
    Real* x = st.data(RealField::X);
    Real* y = st.data(RealField::Y);
    Real* u = st.data(RealField::U);
    Real* v = st.data(RealField::V);
    const std::int32_t* kind = st.data(IntField::Kind);
    const Real* pp = st.data(RealField::P);
    const Real p_max = kernels::max_fluid_value(n, kind, pp);
    kernels::DpcParams prm{s.d.l0,    rm.dpc_distance * s.d.l0, s.d.re, rm.dpc, 0, p_max, dt,
                           s.cfg.rho0};
    Real* du = st.data(RealField::DU);
    Real* dv = st.data(RealField::DV);
    s.collisions +=
        kernels::dpc(n, x, y, u, v, pp, st.data(RealField::KindR), s.cells.view(), prm, du, dv);
    kernels::apply_velocity_change_fluid(n, kind, x, y, u, v, du, dv, dt);
}

void Wcmps::shift(StepState& s, Real dt) {
    ParticleStore& st = s.store;
    const kernels::ShiftFields f{st.data(RealField::X),
                                 st.data(RealField::Y),
                                 st.data(RealField::U),
                                 st.data(RealField::V),
                                 s.cfg.remedies.pnd_continuity ? st.data(RealField::NC) : nullptr,
                                 st.data(RealField::GnX),
                                 st.data(RealField::GnY),
                                 st.data(RealField::N),
                                 st.data(RealField::Dudx),
                                 st.data(RealField::Shear),
                                 st.data(RealField::Dvdy),
                                 st.data(IntField::Kind)};
    kernels::shift(st.size(), f, s.cfg.remedies.shifting, s.d.l0, s.d.n0, dt);
}

void Wcmps::start_continuity_pnd(StepState& s) {
    // n0 (1 + rho0 g (y_top - y) / B)^(1/gamma), also for the surface layer whose summation
    // density is short of n0 only because its kernel support is cut.
    ParticleStore& st = s.store;
    Real* nc = st.data(RealField::NC);
    Real* ncs = st.data(RealField::NCs);
    const Real* x = st.data(RealField::X);
    const Real* y = st.data(RealField::Y);
    const std::int32_t* kind = st.data(IntField::Kind);
    const Real* nsum = st.data(RealField::N);
    const CaseConfig& c = s.cfg;
    for (Index i = 0; i < st.size(); ++i) {
        nc[i] = ncs[i] = (c.remedies.pnd_walls && kind[i] == kWall) ? nsum[i] : Real(0);
        if (kind[i] != kFluid) continue;
        const Real top = s.water_top(x[i], y[i]);
        nc[i] = ncs[i] =
            s.d.n0 * std::pow(1 + c.rho0 * c.g * (top - y[i]) / s.d.stiffness, 1 / c.gamma);
    }
}

}  // namespace wcmps
