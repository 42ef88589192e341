// SPDX-License-Identifier: MIT
#include "engine/solvers/stages.hpp"

#include "kernels/collision.hpp"
#include "kernels/integrate.hpp"
#include "kernels/number_density.hpp"
#include "kernels/pressure.hpp"
#include "kernels/viscous.hpp"
#include "kernels/weight.hpp"

#include <algorithm>
#include <cmath>

namespace wcmps::stages {

void sort(StepState& s) {
    ScopedTimer tm(s.times.sort);
    s.sort_cells(s.store.data(RealField::X), s.store.data(RealField::Y), false);
}

template <class Weight>
void velocity_derivatives(StepState& s, const Weight& w) {
    ScopedTimer tm(s.times.viscous);
    ParticleStore& st = s.store;
    const RemediesConfig& rm = s.cfg.remedies;
    const Index n = st.size();
    const Real* x = st.data(RealField::X);
    const Real* y = st.data(RealField::Y);
    const CellListView cl = s.cells.view();
    // One pass for lap u, grad u and, with SPS, grad nu_t. nu_t of the neighbours is that of
    // the previous step (nu_t needs grad u of every neighbour first, which would cost a second
    // pass): the SPS term 2 S.grad(nu_t) lags by one step of dt ~ 1e-4 s.
    kernels::VelocityDerivatives out{st.data(RealField::LapU), st.data(RealField::LapV),
                                     st.data(RealField::Dudx), st.data(RealField::Shear),
                                     st.data(RealField::Dvdy)};
    if (s.cfg.sps.enabled) {
        out.nut = st.data(RealField::NuT);
        out.gx_nut = st.data(RealField::DU);  // scratch: grad nu_t
        out.gy_nut = st.data(RealField::DV);
    }
    if (rm.pnd_continuity && rm.pnd_diffusion > 0) {
        // delta-MPS diffusion of the continuity PND, in the same pass (method.md §4.2 (a)).
        out.nc = st.data(RealField::NC);
        out.diffusion = st.data(RealField::Dsum);
        out.hydro_coef = s.d.hydro_pnd;
        out.diffusion_walls = rm.pnd_walls;
        if (rm.pnd_diffusion_gradient) {
            // Antuono et al. 2010 (method.md §4.1): the pair term corrected by the mean
            // renormalised gradient of nc at r^n, over the particles that carry one.
            kernels::renormalised_gradient(n, x, y, st.data(RealField::KindR), out.nc, cl, w,
                                           Real(rm.pnd_walls ? kWall : kFluid), s.d.n0,
                                           st.data(RealField::GncX), st.data(RealField::GncY));
            out.diffusion_gx = st.data(RealField::GncX);
            out.diffusion_gy = st.data(RealField::GncY);
        }
    }
    if (rm.artificial_viscosity > 0) {
        out.av_x = st.data(RealField::AvX);
        out.av_y = st.data(RealField::AvY);
        out.av_compressive_only = rm.av_compressive_only;
    }
    out.kind_real = st.data(RealField::KindR);
    out.precision = s.cfg.precision;
    kernels::velocity_derivatives(n, x, y, st.data(RealField::U), st.data(RealField::V),
                                  st.data(IntField::Kind), cl, w, s.d.lap_coef, s.d.grad_coef, out);
}

void sps(StepState& s) {
    ScopedTimer tm(s.times.sps);
    ParticleStore& st = s.store;
    const Index n = st.size();
    Real* nut = st.data(RealField::NuT);
    Real* axs = st.data(RealField::AxS);
    Real* ays = st.data(RealField::AyS);
    if (s.cfg.sps.enabled) {
        const std::int32_t* kind = st.data(IntField::Kind);
        const Real* dudx = st.data(RealField::Dudx);
        const Real* shear = st.data(RealField::Shear);
        const Real* dvdy = st.data(RealField::Dvdy);
        kernels::sps_eddy_viscosity(n, kind, dudx, shear, dvdy, s.cfg.sps.cs, s.d.l0, nut);
        kernels::sps_acceleration(n, kind, dudx, shear, dvdy, st.data(RealField::DU),
                                  st.data(RealField::DV), axs, ays);
        s.nut_max = kernels::max_value(n, nut);
    } else {
        std::fill(nut, nut + n, Real(0));
        std::fill(axs, axs + n, Real(0));
        std::fill(ays, ays + n, Real(0));
        s.nut_max = 0;
    }
}

Real predictor(StepState& s, Real dt, Real theta) {
    ScopedTimer tm(s.times.predictor);
    ParticleStore& st = s.store;
    const kernels::PredictorFields f{
        st.data(RealField::X),    st.data(RealField::Y),    st.data(RealField::U),
        st.data(RealField::V),    st.data(IntField::Kind),  st.data(IntField::Body),
        st.data(RealField::NuT),  st.data(RealField::LapU), st.data(RealField::LapV),
        st.data(RealField::Dudx), st.data(RealField::Dvdy), st.data(RealField::AxS),
        st.data(RealField::AyS),  st.data(RealField::AxP),  st.data(RealField::AyP),
        st.data(RealField::AvX),  st.data(RealField::AvY),  st.data(RealField::Xs),
        st.data(RealField::Ys),   st.data(RealField::Us),   st.data(RealField::Vs),
        st.data(RealField::DivU)};
    kernels::PredictorParams p;
    p.nu = s.cfg.nu;
    p.g = s.cfg.g;
    p.theta = theta;
    p.dt = dt;
    p.gate_v = s.gate_velocity(s.t);
    // Acoustic viscosity alpha l0 c0 (2d/(lambda n0)) sum (u_ij . r_ij / r^2) r_ij w_ij.
    p.av = s.cfg.remedies.artificial_viscosity > 0;
    p.av_coef = s.cfg.remedies.artificial_viscosity * s.d.l0 * s.d.c0 * s.d.lap_coef;
    return kernels::predict(st.size(), f, p);
}

template <class Weight>
Real predict(StepState& s, Real dt, const Weight& w, Real theta) {
    sort(s);
    velocity_derivatives(s, w);
    sps(s);
    return predictor(s, dt, theta);
}

template <class Weight>
void pressure_gradient(StepState& s, const Weight& w) {
    ParticleStore& st = s.store;
    const MpsConfig& mps = s.cfg.mps;
    const Index n = st.size();
    const Real* xs = st.data(RealField::Xs);
    const Real* ys = st.data(RealField::Ys);
    const Real* p = st.data(RealField::P);
    Real* pmin = st.data(RealField::PMin);
    const CellListView cl = s.cells.view();
    if (kernels::needs_separate_pmin(mps.gradient)) {
        ScopedTimer tm(s.times.pmin);
        kernels::neighbour_min(n, xs, ys, p, cl, s.d.re, pmin);
    }
    ScopedTimer tm(s.times.gradient);
    // The same pass flags the particles the collision step may concern (another particle
    // closer than the collision reach at r*), so that the collision pass visits only those.
    kernels::GradientExtras ex;
    if (!kernels::needs_separate_pmin(mps.gradient)) ex.p_min_out = pmin;
    ex.p_over_n = st.data(RealField::PoN);  // scratch of the pnd-weighted form
    ex.precision = s.cfg.precision;
    if (mps.collision) {
        // A pair collides below d_c; a wall face acts on a particle within d_c of the
        // wall-layer line, whose nearest wall particle is then within sqrt(d_c^2 + l0^2/4).
        // 0.2 d_c of margin covers the motion from r* to r^{n+1} (checked in collide()).
        const Real dc = mps.collision_distance * s.d.l0;
        ex.near_flag = st.data(IntField::Near);
        ex.near = std::max(dc, std::sqrt(dc * dc + Real(0.25) * s.d.l0 * s.d.l0)) + Real(0.2) * dc;
    }
    Real* axp = st.data(RealField::AxP);
    Real* ayp = st.data(RealField::AyP);
    kernels::pressure_gradient(mps.gradient, n, xs, ys, p, pmin, st.data(RealField::N),
                               st.data(IntField::Kind), cl, w, s.d.grad_coef, axp, ayp, ex);
    if (s.cfg.remedies.corrected_gradient) {
        // The MPS sum times C = [(1/n0) sum w r r^T / r^2]^-1, i.e. grad = (1/d) M^-1 (d/n0)
        // sum. On a full lattice M = I/d and nothing changes; at the free surface M is
        // singular, so only particles whose M is well conditioned (det M above
        // remedies.corrected_gradient_det_min times its lattice value 1/d^2) are corrected.
        kernels::apply_corrective_matrix(
            n, st.data(IntField::Kind), st.data(IntField::Surface), st.data(RealField::Mxx),
            st.data(RealField::Mxy), st.data(RealField::Myy),
            s.cfg.remedies.corrected_gradient_det_min / (kDim * kDim), axp, ayp);
    }
}

Real correct(StepState& s, Real dt, Real theta, Real& shift2) {
    ScopedTimer tm(s.times.corrector);
    ParticleStore& st = s.store;
    return kernels::correct(st.size(), st.data(RealField::X), st.data(RealField::Y),
                            st.data(RealField::U), st.data(RealField::V), st.data(IntField::Kind),
                            st.data(RealField::Xs), st.data(RealField::Ys), st.data(RealField::Us),
                            st.data(RealField::Vs), st.data(RealField::AxP),
                            st.data(RealField::AyP), s.cfg.rho0, theta, dt, shift2);
}

void collide(StepState& s, Real dt, Real disp2b, Real shift2) {
    ScopedTimer tm(s.times.collision);
    ParticleStore& st = s.store;
    const Index n = st.size();
    const Real dc = s.cfg.mps.collision_distance * s.d.l0;
    // The flags were set at r*; pairs may have closed by at most 2 |r^{n+1} - r*| since,
    // which must stay below the 0.2 d_c margin, else every particle is visited.
    const bool flags_valid = 4 * shift2 < (Real(0.2) * dc) * (Real(0.2) * dc);
    s.resort_if_moved(disp2b, RealField::X, RealField::Y);
    Real* x = st.data(RealField::X);
    Real* y = st.data(RealField::Y);
    Real* u = st.data(RealField::U);
    Real* v = st.data(RealField::V);
    const std::int32_t* kind = st.data(IntField::Kind);
    const std::int32_t* near = st.data(IntField::Near);
    s.targets.clear();
    for (Index i = 0; i < n; ++i)
        if (kind[i] == kFluid && (!flags_valid || near[i])) s.targets.push_back(i);
    Real* du = st.data(RealField::DU);
    Real* dv = st.data(RealField::DV);
    const Index nt = static_cast<Index>(s.targets.size());
    s.collisions +=
        kernels::collision(n, x, y, u, v, st.data(RealField::KindR), st.data(RealField::WallNx),
                           st.data(RealField::WallNy), s.cells.view(), dc,
                           s.cfg.mps.collision_restitution, du, dv, s.targets.data(), nt);
    kernels::apply_velocity_change(nt, s.targets.data(), x, y, u, v, du, dv, dt);
}

void dummy_pressure_from_walls(StepState& s, const Real* ys) {
    ParticleStore& st = s.store;
    const Index n = st.size();
    const std::int32_t* id = st.data(IntField::Id);
    Index max_id = 0;
    for (Index i = 0; i < n; ++i)
        max_id = std::max(max_id, id[i]);
    s.index_of_id.assign(static_cast<std::size_t>(max_id) + 1, -1);
    kernels::invert_ids(n, id, s.index_of_id.data());
    kernels::dummy_pressure_from_parent(n, st.data(IntField::Kind), st.data(IntField::Parent),
                                        s.index_of_id.data(), ys, s.cfg.rho0 * s.cfg.g,
                                        st.data(RealField::P));
}

void hydrostatic_guess(StepState& s) {
    // The implicit solvers start from the last step's pressure; at t = 0 that is the
    // hydrostatic pressure rho0 g (y_top - y) of each water block (0 elsewhere). From p = 0 the
    // relaxed Jacobi iteration of IISPH, which carries information one neighbour per sweep,
    // does not build the pressure of a 30-particle column within its 100 iterations, and the
    // first step compresses the column (4.5 % density error, 0.8 m/s in a still tank).
    ParticleStore& st = s.store;
    Real* p = st.data(RealField::P);
    const Real* x = st.data(RealField::X);
    const Real* y = st.data(RealField::Y);
    const std::int32_t* kind = st.data(IntField::Kind);
    for (Index i = 0; i < st.size(); ++i)
        p[i] =
            kind[i] == kFluid ? s.cfg.rho0 * s.cfg.g * (s.water_top(x[i], y[i]) - y[i]) : Real(0);
}

template void velocity_derivatives<kernels::CubicWeight>(StepState&, const kernels::CubicWeight&);
template Real predict<kernels::CubicWeight>(StepState&, Real, const kernels::CubicWeight&, Real);
template void pressure_gradient<kernels::CubicWeight>(StepState&, const kernels::CubicWeight&);

}  // namespace wcmps::stages
