// SPDX-License-Identifier: MIT
#include "engine/simulation.hpp"

#include "engine/step_internal.hpp"
#include "engine/stop.hpp"
#include "kernels/collision.hpp"
#include "kernels/kinds.hpp"
#include "kernels/lattice.hpp"
#include "kernels/number_density.hpp"
#include "kernels/viscous.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace wcmps {

Simulation::Simulation(const CaseConfig& cfg) : cfg_(cfg) {
    derive();
    if (cfg_.method == Method::Mps) {
        implicit_ = std::make_unique<Implicit>();
        kernels::ppe::Params& q = implicit_->ppe;
        namespace ppe = kernels::ppe;
        q.laplacian = cfg_.implicit_mps.laplacian == PpeLaplacian::Hl ? ppe::Laplacian::HL
                                                                      : ppe::Laplacian::Standard;
        q.source = cfg_.implicit_mps.source == PpeSource::Mixed   ? ppe::Source::Mixed
                   : cfg_.implicit_mps.source == PpeSource::Hs    ? ppe::Source::HS
                   : cfg_.implicit_mps.source == PpeSource::HsEcs ? ppe::Source::HS_ECS
                                                                  : ppe::Source::Pnd;
        q.rho0 = cfg_.rho0;
        q.n0 = d_.n0;
        q.n0_lap = d_.n0_lap;
        q.lambda_lap = d_.lambda;
        q.gamma_r = cfg_.implicit_mps.gamma_r;
        q.alpha = cfg_.implicit_mps.compressibility;
        q.dummy_gravity = cfg_.g;
    } else if (cfg_.method == Method::Iisph) {
        implicit_ = std::make_unique<Implicit>();
        const Real h = cfg_.iisph.h * d_.l0;
        implicit_->spline = kernels::iisph::CubicSpline2D(h);
        kernels::iisph::Params& q = implicit_->iisph;
        q.rho0 = cfg_.rho0;
        q.mass = kernels::iisph::calibrated_mass(h, d_.l0, cfg_.rho0);  // method.md §5
        q.omega = cfg_.iisph.omega;
        q.cell_size = d_.cell_size;
        q.boundary_force_factor = cfg_.iisph.lattice_volume ? 2 : 1;
        q.absolute_error = cfg_.iisph.absolute_error;
        implicit_->control.eta = cfg_.iisph.eta;
        implicit_->control.min_iter = cfg_.iisph.min_iterations;
        implicit_->control.warm_start = cfg_.iisph.warm_start;
        implicit_->control.max_iter = cfg_.iisph.max_iterations;
    }
    eos_.rho0 = cfg_.rho0;
    eos_.c0 = d_.c0;
    eos_.gamma = cfg_.gamma;
    eos_.n0 = d_.n0;
    eos_.beta = cfg_.mps.beta;
    eos_.clip_negative = cfg_.mps.clip_negative;
    eos_.walls_continuity =
        cfg_.remedies.pnd_walls;  // the loader requires continuity + kernel rate

    poll_stop("the set-up");
    const SceneInfo& s = d_.scene;
    grid_ = CellGrid(s.grid_x0, s.grid_y0, s.grid_x1, s.grid_y1, d_.cell_size, CellOrder::Morton);
    // Initial pressure: from the lattice number density (zero inside, as the lattice is n0).
    sort_cells(store_.data(RealField::X), store_.data(RealField::Y), false);
    const Index n = store_.size();
    if (cfg_.method == Method::Wcmps) {
        kernels::number_density(n, store_.data(RealField::X), store_.data(RealField::Y),
                                cells_.view(), w_, store_.data(RealField::N));
        if (cfg_.remedies.pnd_continuity) init_continuity_pnd();
        compute_pressure(store_.data(RealField::X), store_.data(RealField::Y));
    } else if (cfg_.method == Method::Mps) {
        // p = 0 at rest on the uncompressed lattice: the first solve builds the pressure.
        kernels::number_density(n, store_.data(RealField::X), store_.data(RealField::Y),
                                cells_.view(), wdc_, store_.data(RealField::N));
        hydrostatic_guess();
    } else {
        init_iisph();
    }
    backup_.copy_state_from(store_);
}

void Simulation::derive() {
    d_.l0 = cfg_.spacing;
    Real reach = 0;  // largest interaction radius of the method [m]
    if (cfg_.method == Method::Mps) {
        // method.md §3.1: the WC-MPS weight (1 - r/re)^3, finite at r = 0, with re_density for
        // n, grad and the sources and re_laplacian for the Laplacian (Poisson equation and
        // viscosity). Koshizuka-Oka's re/r - 1 was removed: notebook/2026-12-18-removed-options.md.
        d_.re = effective_radius(cfg_);
        wdc_ = kernels::CubicWeight(d_.re);
        wlc_ = kernels::CubicWeight(cfg_.implicit_mps.re_laplacian * d_.l0);
        const auto ld = kernels::square_lattice_constants(wdc_, d_.l0);
        const auto ll = kernels::square_lattice_constants(wlc_, d_.l0);
        d_.n0 = ld.n0;
        d_.lambda = ll.lambda;
        d_.lattice_neighbours = ld.neighbours;
        d_.grad_coef = kDim / d_.n0;
        d_.n0_lap = ll.n0;
        d_.lap_coef = 2 * kDim / (ll.lambda * ll.n0);
        w_ = kernels::CubicWeight(d_.re);  // not used by the step; keeps kappa defined
        reach = wlc_.re;
    } else {
        // WC-MPS: the (1 - r/re)^3 weight (method.md §1.1). IISPH: its cubic spline has support
        // 2h; the viscous Laplacian (the MPS one, shared by the methods) uses re = 2h so that
        // the one cell list serves both.
        d_.re = effective_radius(cfg_);
        w_ = kernels::CubicWeight(d_.re);
        const auto lat = kernels::square_lattice_constants(w_, d_.l0);
        d_.n0 = lat.n0;
        d_.lambda = lat.lambda;
        d_.lattice_neighbours = lat.neighbours;
        d_.grad_coef = kDim / d_.n0;
        d_.n0_lap = d_.n0;
        d_.lap_coef = 2 * kDim / (d_.lambda * d_.n0);
        reach = d_.re;
    }

    d_.c0 = sound_speed(cfg_);
    d_.c0_derived = !cfg_.sound_speed;
    d_.stiffness = cfg_.rho0 * d_.c0 * d_.c0 / cfg_.gamma;
    d_.hydro_pnd = d_.n0 * cfg_.g / (d_.c0 * d_.c0);
    d_.kappa = kernels::lattice_compression_exponent(w_, d_.l0);
    // The implicit methods are incompressible: their lattice starts uncompressed.
    CaseConfig scene_cfg = cfg_;
    if (cfg_.method != Method::Wcmps) scene_cfg.hydrostatic_init = false;
    d_.scene = build_scene(scene_cfg, d_.re, d_.stiffness, d_.kappa, store_);
    // The cell list is built at r^n and reused at r* and r^{n+1}: a skin of 0.1 l0 allows
    // each particle to move 0.05 l0 per step (typically 0.02 l0 at C = 0.2); more triggers a
    // re-sort.
    d_.skin = Real(0.1) * d_.l0;
    d_.cell_size = reach + d_.skin;
    // The implicit methods have no acoustic limit (method.md §3.1, §5: CFL on u_max only).
    d_.dt_acoustic = acoustic_dt(cfg_);
    d_.dt_body = body_force_dt(cfg_);
}

Real effective_radius(const CaseConfig& c) {
    // method.md §1.1 (WC-MPS: re = mps.re l0), §3.1 (implicit MPS: the number density's radius),
    // §5 (IISPH: the cubic spline's support 2h, which the shared viscous Laplacian also uses).
    switch (c.method) {
        case Method::Mps:
            return c.implicit_mps.re_density * c.spacing;
        case Method::Iisph:
            return 2 * c.iisph.h * c.spacing;
        case Method::Wcmps:
            break;
    }
    return c.mps.re * c.spacing;
}

Real sound_speed(const CaseConfig& c) {
    if (c.sound_speed) return *c.sound_speed;
    // method.md §1.8 [Rec]: c0 = max(10 u_max, 10 sqrt(g H)) with u_max = 2 sqrt(g H).
    const Real H = water_height(c);
    return std::max(10 * 2 * std::sqrt(c.g * H), 10 * std::sqrt(c.g * H));
}

Real acoustic_dt(const CaseConfig& c) {
    // The implicit methods have no acoustic limit (method.md §3.1, §5: CFL on u_max only).
    return c.method == Method::Wcmps ? c.courant * c.spacing / sound_speed(c)
                                     : std::numeric_limits<Real>::infinity();
}

Real body_force_dt(const CaseConfig& c) {
    return c.g > 0 ? Real(0.25) * std::sqrt(c.spacing / c.g)
                   : std::numeric_limits<Real>::infinity();
}

Real dt_upper_bound(const CaseConfig& c) {
    // The limits of next_dt() that do not depend on the flow: the step can only be shorter.
    Real dt = std::min({acoustic_dt(c), body_force_dt(c), c.dt_max});
    if (c.nu > 0) dt = std::min(dt, Real(0.125) * c.spacing * c.spacing / c.nu);
    return dt;
}

Index Simulation::count(Kind k) const {
    const std::int32_t* kind = store_.data(IntField::Kind);
    Index c = 0;
    for (Index i = 0; i < store_.size(); ++i)
        c += kind[i] == static_cast<std::int32_t>(k);
    return c;
}

Simulation::~Simulation() = default;

std::string Simulation::save_state() const {
    // Doubles are written with enough digits to be read back exactly (nlohmann::json).
    nlohmann::json lost = nlohmann::json::array();
    for (const LostParticle& p : lost_)
        lost.push_back({p.id, p.t, p.x, p.y, p.reason});
    const nlohmann::json j = {
        {"t", t_},
        {"steps", steps_},
        {"dt", dt_},
        {"dt_min", dt_min_},
        {"dt_max_seen", dt_max_seen_},
        {"dt_scale", dt_scale_},
        {"u_max", u_max_},
        {"nut_max", nut_max_},
        {"density_error", density_error_},
        {"peak_density_error", peak_density_error_},
        {"collisions", collisions_},
        {"resorts", resorts_},
        {"outflow", outflow_},
        {"gate_removed", gate_removed_},
        {"lost", lost},
        {"solver",
         {solver_.solves, solver_.iterations, solver_.max_iterations, solver_.last_residual,
          solver_.max_residual, solver_.not_converged, solver_.fallbacks, solver_.rows,
          solver_.retries}},
        {"fluid", count(Kind::Fluid)},
    };
    return j.dump();
}

void Simulation::restore_state(const ParticleStore& particles, const std::string& state) {
    const nlohmann::json j = nlohmann::json::parse(state);
    const Index fluid = j.at("fluid").get<Index>();
    Index nf = 0, nb = 0;
    for (Index i = 0; i < particles.size(); ++i)
        (particles.data(IntField::Kind)[i] == kFluid ? nf : nb) += 1;
    // The walls are rebuilt from the case: their number must match (the gate may be gone).
    Index nb_case = 0;
    for (Index i = 0; i < store_.size(); ++i)
        nb_case += store_.data(IntField::Kind)[i] != kFluid ? 1 : 0;
    if (nf != fluid || (nb != nb_case && !j.at("gate_removed").get<bool>() &&
                        !(cfg_.gate.enabled && nb < nb_case)))
        throw std::runtime_error("the checkpoint's particles (" + std::to_string(nf) + " fluid, " +
                                 std::to_string(nb) + " boundary) do not fit this case (" +
                                 std::to_string(nb_case) + " boundary)");
    store_.copy_state_from(particles);
    restore_scalars(j);
    backup_.copy_state_from(store_);
    backup_time_ = t_;
    backup_step_ = steps_;
}

void Simulation::restore_scalars(const nlohmann::json& j) {
    t_ = j.at("t").get<Real>();
    steps_ = j.at("steps").get<long>();
    dt_ = j.at("dt").get<Real>();
    dt_min_ = j.at("dt_min").get<Real>();
    dt_max_seen_ = j.at("dt_max_seen").get<Real>();
    dt_scale_ = j.value("dt_scale", Real(1));  // absent in checkpoints before iisph.retries
    u_max_ = j.at("u_max").get<Real>();
    nut_max_ = j.at("nut_max").get<Real>();
    density_error_ = j.at("density_error").get<Real>();
    peak_density_error_ = j.at("peak_density_error").get<Real>();
    collisions_ = j.at("collisions").get<long long>();
    resorts_ = j.at("resorts").get<long>();
    outflow_ = j.at("outflow").get<long>();
    gate_removed_ = j.at("gate_removed").get<bool>();
    lost_.clear();
    for (const auto& e : j.at("lost"))
        lost_.push_back({e[0].get<std::int32_t>(), e[1].get<Real>(), e[2].get<Real>(),
                         e[3].get<Real>(), e[4].get<std::string>()});
    const auto& s = j.at("solver");
    solver_ = {s[0].get<long>(),   s[1].get<long long>(), s[2].get<int>(),
               s[3].get<double>(), s[4].get<double>(),    s[5].get<long>(),
               s[6].get<long>(),   s[7].get<long>(),      s.size() > 8 ? s[8].get<long>() : 0};
}

Real Simulation::gate_velocity(Real t) const {
    if (!cfg_.gate.enabled || cfg_.gate.instant) return 0;
    return t >= cfg_.gate.lift_start ? cfg_.gate.lift_speed : Real(0);
}

Real Simulation::next_dt() const {
    // method.md §1.8: the minimum of the acoustic, advective, viscous and body-force limits.
    const Real l0 = d_.l0;
    Real dt = std::min({d_.dt_acoustic, d_.dt_body, cfg_.dt_max});
    const Real u = std::max(u_max_, gate_velocity(t_));
    if (u > 0) dt = std::min(dt, cfg_.courant * l0 / u);
    const Real nu = cfg_.nu + nut_max_;
    if (nu > 0) dt = std::min(dt, Real(0.125) * l0 * l0 / nu);
    dt *= dt_scale_;  // < 1 only for IISPH after a stalled pressure iteration
    // Land exactly on time.end and on the output times. The implicit methods take the last
    // stretch in two equal steps when it is shorter than two steps, so that no step is
    // shorter than half the CFL step: their pressure removes the whole density error within
    // one step, so it grows as 1/dt^2 and the velocity it gives as 1/dt. A 2.5 us step that
    // landed on an output time threw the Martin & Moyce front (IISPH, a/20) from 0.7 to
    // 4.6 m/s with 15.7 MPa, where the 1 ms steps before had 0.4 kPa. WC-MPS keeps the plain
    // landing (its pressure is the equation of state's, independent of dt).
    const bool split = cfg_.method != Method::Wcmps;
    const auto land = [&](Real gap) {
        if (gap < dt * (1 + 1e-9)) return gap;
        if (split && gap < 2 * dt) return Real(0.5) * gap;
        return dt;
    };
    const Real left = cfg_.t_end - t_;
    if (left > 0) dt = land(left);
    const Real to_stop = stop_ - t_;
    if (to_stop > 1e-12) dt = land(to_stop);
    return dt;
}

void Simulation::sort_cells(const Real* x, const Real* y, bool all_fields) {
    const BinResult r = cells_.sort_and_build(grid_, store_, x, y, all_fields);
    if (!r.outside.empty()) {
        // check_state() removes escaping fluid before this can happen; only a NaN or a
        // particle moved out of the grid within one step lands here.
        const Index i = r.outside.front();
        Failure f;
        f.kind = "escape";
        f.t = t_;
        f.step = steps_;
        f.id = store_.data(IntField::Id)[i];
        f.x = x[i];
        f.y = y[i];
        std::ostringstream os;
        os << "particle " << f.id << " left the domain at t = " << t_ << " s (step " << steps_
           << ") at (" << f.x << ", " << f.y << ") m";
        f.message = os.str();
        throw SimulationFailure(f);
    }
    // The kinds as Real for the neighbour kernels, in the new order (kernels/kinds.hpp).
    kernels::kinds_as_real(store_.size(), store_.data(IntField::Kind),
                           store_.data(RealField::KindR));
}

void Simulation::step() {
    if (!interruptible_) {
        advance();
        return;
    }
    // A long step may be stopped in the middle (engine/stop.hpp): its start is kept, and the
    // particles and the scalar state return to it, so that the state is that of the last
    // complete step (the one a checkpoint then holds).
    step_start_.copy_state_from(store_);
    const nlohmann::json start = nlohmann::json::parse(save_state());
    try {
        advance();
    } catch (const StopRequested&) {
        store_.copy_state_from(step_start_);
        restore_scalars(start);
        throw;
    }
}

void Simulation::poll(const char* where) const {
    if (interruptible_) poll_stop(where);
}

void Simulation::advance() {
    // The last good state is kept every kBackupInterval steps: a copy per step would cost 5 %
    // of a step at 10^4 particles, and a state a few steps old diagnoses a blow-up as well.
    if (keep_backup_ && steps_ % kBackupInterval == 0) {
        backup_.copy_state_from(store_);
        backup_time_ = t_;
        backup_step_ = steps_;
    }
    Real dt = next_dt();
    if (cfg_.gate.enabled && cfg_.gate.instant && !gate_removed_ && t_ >= cfg_.gate.lift_start) {
        std::vector<Index> gate;
        const std::int32_t* body = store_.data(IntField::Body);
        for (Index i = 0; i < store_.size(); ++i)
            if (body[i] == 1) gate.push_back(i);
        remove_particles(gate, {}, false);
        gate_removed_ = true;
    }

    switch (cfg_.method) {
        case Method::Wcmps:
            step_wcmps(dt);
            break;
        case Method::Mps:
            step_mps(dt);
            break;
        case Method::Iisph: {
            // A step whose pressure iteration stalls at the cap is redone from the same state
            // with half the time step (the density error of the prediction falls as dt^2),
            // up to iisph.retries times; the next steps grow back to the CFL step.
            int attempt = 0;
            while (!step_iisph(dt, attempt)) {
                ++attempt;
                ++solver_.retries;
                dt *= Real(0.5);
                dt_scale_ *= Real(0.5);
            }
            if (attempt == 0) dt_scale_ = std::min(Real(1), dt_scale_ * Real(1.25));
            break;
        }
    }

    t_ += dt;
    ++steps_;
    dt_ = dt;
    dt_min_ = steps_ == 1 ? dt : std::min(dt_min_, dt);
    dt_max_seen_ = std::max(dt_max_seen_, dt);
    {
        ScopedTimer tm(times_.checks);
        check_state();
    }
}

void Simulation::resort_if_moved(Real disp2, RealField fx, RealField fy) {
    if (4 * disp2 > d_.skin * d_.skin) {
        // Particles moved more than skin/2 since the sort at r^n: the cell list no longer
        // covers re at the positions (fx, fy) (r* after the predictor, r^{n+1} after the
        // corrector). Re-sort at them, every field along.
        sort_cells(store_.data(fx), store_.data(fy), true);
        ++resorts_;
    }
}

template <class Weight>
Real Simulation::predict(Real dt, const Weight& w, Real theta) {
    // Sort and cell list at r^n, then the predictor (method.md §1.6 step 2, §3.1 step 1, §5
    // steps 2-3): u* = u^n + dt [g + (nu + nu_t) lap u + 2 S.grad nu_t + (1 - theta) a_p^n],
    // r* = r^n + dt u*. Returns the largest squared displacement of a fluid particle [m^2].
    Real* x = store_.data(RealField::X);
    Real* y = store_.data(RealField::Y);
    {
        ScopedTimer tm(times_.sort);
        sort_cells(x, y, false);
    }
    const Index n = store_.size();
    // Pointers after the sort (reorder swaps buffers).
    x = store_.data(RealField::X);
    y = store_.data(RealField::Y);
    Real* u = store_.data(RealField::U);
    Real* v = store_.data(RealField::V);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const std::int32_t* body = store_.data(IntField::Body);
    Real* nut = store_.data(RealField::NuT);
    Real* lapu = store_.data(RealField::LapU);
    Real* lapv = store_.data(RealField::LapV);
    Real* dudx = store_.data(RealField::Dudx);
    Real* shear = store_.data(RealField::Shear);
    Real* dvdy = store_.data(RealField::Dvdy);
    Real* axs = store_.data(RealField::AxS);
    Real* ays = store_.data(RealField::AyS);
    Real* axp = store_.data(RealField::AxP);
    Real* ayp = store_.data(RealField::AyP);
    Real* xs = store_.data(RealField::Xs);
    Real* ys = store_.data(RealField::Ys);
    Real* us = store_.data(RealField::Us);
    Real* vs = store_.data(RealField::Vs);
    Real* div = store_.data(RealField::DivU);
    const CellListView cl = cells_.view();

    // ---- Predictor (method.md §1.6 step 2): viscous and SPS terms from u^n at r^n ----
    Real* gxn = store_.data(RealField::DU);  // scratch: grad nu_t
    Real* gyn = store_.data(RealField::DV);
    {
        ScopedTimer tm(times_.viscous);
        // One pass for lap u, grad u and, with SPS, grad nu_t. nu_t of the neighbours is that
        // of the previous step (nu_t needs grad u of every neighbour first, which would cost a
        // second pass): the SPS term 2 S.grad(nu_t) lags by one step of dt ~ 1e-4 s.
        kernels::VelocityDerivatives out{lapu, lapv, dudx, shear, dvdy};
        if (cfg_.sps.enabled) {
            out.nut = nut;
            out.gx_nut = gxn;
            out.gy_nut = gyn;
        }
        if (cfg_.remedies.pnd_continuity && cfg_.remedies.pnd_diffusion > 0) {
            // delta-MPS diffusion of the continuity PND, in the same pass (method.md §4.2 (a)).
            out.nc = store_.data(RealField::NC);
            out.diffusion = store_.data(RealField::Dsum);
            out.hydro_coef = d_.hydro_pnd;
            out.diffusion_walls = cfg_.remedies.pnd_walls;
            if (cfg_.remedies.pnd_diffusion_gradient) {
                // Antuono et al. 2010 (method.md §4.1): the pair term corrected by the mean
                // renormalised gradient of nc at r^n, over the particles that carry one.
                kernels::renormalised_gradient(n, x, y, store_.data(RealField::KindR), out.nc, cl,
                                               w, Real(cfg_.remedies.pnd_walls ? kWall : kFluid),
                                               d_.n0, store_.data(RealField::GncX),
                                               store_.data(RealField::GncY));
                out.diffusion_gx = store_.data(RealField::GncX);
                out.diffusion_gy = store_.data(RealField::GncY);
            }
        }
        if (cfg_.remedies.artificial_viscosity > 0) {
            out.av_x = store_.data(RealField::AvX);
            out.av_y = store_.data(RealField::AvY);
            out.av_compressive_only = cfg_.remedies.av_compressive_only;
        }
        out.kind_real = store_.data(RealField::KindR);
        kernels::velocity_derivatives(n, x, y, u, v, kind, cl, w, d_.lap_coef, d_.grad_coef, out);
    }
    {
        ScopedTimer tm(times_.sps);
        Real nut_max = 0;
        if (cfg_.sps.enabled) {
            kernels::sps_eddy_viscosity(n, kind, dudx, shear, dvdy, cfg_.sps.cs, d_.l0, nut);
            kernels::sps_acceleration(n, kind, dudx, shear, dvdy, gxn, gyn, axs, ays);
#pragma omp parallel for default(none) shared(n, nut) reduction(max : nut_max) schedule(static)
            for (Index i = 0; i < n; ++i)
                nut_max = std::max(nut_max, nut[i]);
        } else {
            std::fill(nut, nut + n, Real(0));
            std::fill(axs, axs + n, Real(0));
            std::fill(ays, ays + n, Real(0));
        }
        nut_max_ = nut_max;
    }
    Real disp2 = 0;
    {
        ScopedTimer tm(times_.predictor);
        const Real nu = cfg_.nu, g = cfg_.g, om = 1 - theta;
        const Real vg = gate_velocity(t_);
        // Acoustic viscosity alpha l0 c0 (2d/(lambda n0)) sum (u_ij . r_ij / r^2) r_ij w_ij.
        const bool av = cfg_.remedies.artificial_viscosity > 0;
        const Real av_coef = cfg_.remedies.artificial_viscosity * d_.l0 * d_.c0 * d_.lap_coef;
        const Real* avx = store_.data(RealField::AvX);
        const Real* avy = store_.data(RealField::AvY);
#pragma omp parallel for default(none)                                                             \
    shared(n, x, y, u, v, kind, body, nut, lapu, lapv, dudx, dvdy, axs, ays, axp, ayp, xs, ys, us, \
           vs, div, nu, g, om, dt, vg, av, av_coef, avx, avy) reduction(max                        \
                                                                        : disp2) schedule(static)
        for (Index i = 0; i < n; ++i) {
            div[i] = dudx[i] + dvdy[i];
            if (kind[i] == kFluid) {
                const Real nue = nu + nut[i];
                // u* = u^n + dt [ g + (nu + nu_t) lap u + 2 S.grad nu_t + (1 - theta) a_p^n ]
                us[i] = u[i] + dt * (nue * lapu[i] + axs[i] + om * axp[i] +
                                     (av ? av_coef * avx[i] : Real(0)));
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
    }
    return disp2;
}

template Real Simulation::predict<kernels::CubicWeight>(Real, const kernels::CubicWeight&, Real);

void Simulation::step_wcmps(Real dt) {
    const Real disp2 = predict(dt, w_, cfg_.mps.theta);
    poll("the predictor");
    {
        ScopedTimer tm(times_.sort);
        resort_if_moved(disp2, RealField::Xs, RealField::Ys);
    }
    const Index n = store_.size();
    const std::int32_t* kind = store_.data(IntField::Kind);
    Real* xs = store_.data(RealField::Xs);
    Real* ys = store_.data(RealField::Ys);
    Real* us = store_.data(RealField::Us);
    Real* vs = store_.data(RealField::Vs);
    Real* nd = store_.data(RealField::N);
    const CellListView cl2 = cells_.view();

    // ---- Number density at r* and pressure (steps 3-4) ----
    {
        ScopedTimer tm(times_.density);
        if (cfg_.remedies.pnd_continuity || cfg_.remedies.shifting > 0 ||
            cfg_.remedies.corrected_gradient) {
            kernels::DensityMoments mo{store_.data(RealField::GnX), store_.data(RealField::GnY),
                                       store_.data(RealField::Mxx), store_.data(RealField::Mxy),
                                       store_.data(RealField::Myy), 1 / d_.n0};
            if (cfg_.remedies.pnd_continuity) {
                mo.u = us;
                mo.v = vs;
                mo.rate = store_.data(RealField::DivS);
            }
            kernels::number_density_moments(n, xs, ys, kind, cl2, w_, nd, mo);
            if (cfg_.remedies.pnd_walls) {
                const Real* kr = store_.data(RealField::KindR);
                const Real* nc = store_.data(RealField::NC);
                Real* lgx = nullptr;
                Real* lgy = nullptr;
                if (cfg_.remedies.pnd_diffusion_gradient && cfg_.remedies.pnd_diffusion > 0) {
                    // Again at r*: the sort since the predictor does not carry scratch fields.
                    lgx = store_.data(RealField::GncX);
                    lgy = store_.data(RealField::GncY);
                    kernels::renormalised_gradient(n, xs, ys, kr, nc, cl2, w_, Real(kWall), d_.n0,
                                                   lgx, lgy);
                }
                kernels::wall_pnd_rate_and_diffusion(
                    n, xs, ys, us, vs, kr, nc, cl2, w_, d_.hydro_pnd, lgx, lgy,
                    store_.data(RealField::DivS), store_.data(RealField::Dsum));
            }
        } else {
            kernels::number_density(n, xs, ys, cl2, w_, nd);
        }
    }
    if (cfg_.remedies.pnd_continuity) {
        // n^{n+1} = n^n + dt [ R + delta l0 c0 (2d/(lambda n0)) sum (n_j - n_i - n^H) w ] with the
        // rate R = sum w'(r) (r_j - r_i).(u*_j - u*_i) / r, the exact time derivative of the
        // summation at r* (method.md §4.2).
        const Real* nc = store_.data(RealField::NC);
        Real* ncs = store_.data(RealField::NCs);
        const Real* dv = store_.data(RealField::DivS);
        const Real* ds = store_.data(RealField::Dsum);
        const Real coef = cfg_.remedies.pnd_diffusion > 0
                              ? cfg_.remedies.pnd_diffusion * d_.l0 * d_.c0 * d_.lap_coef
                              : 0;
        // The wall layer's own delta (remedies.pnd_diffusion_walls): the sensors read it.
        const Real coef_w = cfg_.remedies.pnd_diffusion > 0
                                ? cfg_.remedies.pnd_diffusion_walls * d_.l0 * d_.c0 * d_.lap_coef
                                : 0;
        // A free-surface particle (summation n* < beta n0) is at the reference density: its
        // continuity PND is reset to n0, which keeps the cut support from accumulating error.
        const Real* nsum = store_.data(RealField::N);
        const Real n_surf = cfg_.mps.beta * d_.n0, n0 = d_.n0;
        const bool walls = cfg_.remedies.pnd_walls;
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
    {
        poll("the number density");
        ScopedTimer tm(times_.eos);
        compute_pressure(xs, ys);
    }
    Real disp2b = 0, shift2 = 0;
    poll("the equation of state");
    gradient_and_corrector(dt, w_, cfg_.mps.theta, disp2b, shift2);
    // ---- Collision (step 6) at r^{n+1} ----
    if (cfg_.remedies.dpc > 0) {
        // Dynamic pair-wise collision (Jandaghian et al. 2021, method.md §4.4) in place of the
        // fixed-restitution collision: every fluid particle, pairs closer than dpc_distance.
        ScopedTimer tm(times_.collision);
        resort_if_moved(disp2b, RealField::X, RealField::Y);
        Real* x = store_.data(RealField::X);
        Real* y = store_.data(RealField::Y);
        Real* u = store_.data(RealField::U);
        Real* v = store_.data(RealField::V);
        kind = store_.data(IntField::Kind);
        const Real* pp = store_.data(RealField::P);
        Real p_max = 0;
#pragma omp parallel for default(none) shared(n, kind, pp) reduction(max : p_max) schedule(static)
        for (Index i = 0; i < n; ++i)
            if (kind[i] == kFluid) p_max = std::max(p_max, pp[i]);
        kernels::DpcParams prm{
            d_.l0,    cfg_.remedies.dpc_distance * d_.l0, d_.re, cfg_.remedies.dpc, 0, p_max, dt,
            cfg_.rho0};
        Real* du = store_.data(RealField::DU);
        Real* dv = store_.data(RealField::DV);
        collisions_ += kernels::dpc(n, x, y, u, v, pp, store_.data(RealField::KindR), cells_.view(),
                                    prm, du, dv);
#pragma omp parallel for default(none) shared(n, kind, x, y, u, v, du, dv, dt) schedule(static)
        for (Index i = 0; i < n; ++i) {
            if (kind[i] != kFluid) continue;
            u[i] += du[i];
            v[i] += dv[i];
            x[i] += dt * du[i];
            y[i] += dt * dv[i];
        }
    } else if (cfg_.mps.collision) {
        collide(dt, disp2b, shift2);
    }

    if (cfg_.remedies.pnd_continuity) {
        std::copy(store_.data(RealField::NCs), store_.data(RealField::NCs) + n,
                  store_.data(RealField::NC));
    }
    if (cfg_.remedies.shifting > 0) shift_particles(dt);
}

template <class Weight>
void Simulation::gradient_and_corrector(Real dt, const Weight& w, Real theta, Real& disp2b,
                                        Real& shift2) {
    const Index n = store_.size();
    Real* x = store_.data(RealField::X);
    Real* y = store_.data(RealField::Y);
    Real* u = store_.data(RealField::U);
    Real* v = store_.data(RealField::V);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const Real* xs = store_.data(RealField::Xs);
    const Real* ys = store_.data(RealField::Ys);
    const Real* us = store_.data(RealField::Us);
    const Real* vs = store_.data(RealField::Vs);
    Real* axp = store_.data(RealField::AxP);
    Real* ayp = store_.data(RealField::AyP);
    const Real* nd = store_.data(RealField::N);
    const Real* p = store_.data(RealField::P);
    Real* pmin = store_.data(RealField::PMin);
    const CellListView cl2 = cells_.view();
    Real d2b = 0, s2 = 0;
    if (kernels::needs_separate_pmin(cfg_.mps.gradient)) {
        ScopedTimer tm(times_.pmin);
        kernels::neighbour_min(n, xs, ys, p, cl2, d_.re, pmin);
    }
    // ---- Corrector (step 5): u^{n+1} = u* - theta dt grad p^{n+1} / rho0 at r* ----
    // The same pass flags the particles the collision step may concern (another particle
    // closer than the collision reach at r*), so that the collision pass visits only those.
    const Real dc = cfg_.mps.collision_distance * d_.l0;
    std::int32_t* near = store_.data(IntField::Near);
    {
        ScopedTimer tm(times_.gradient);
        kernels::GradientExtras ex;
        if (!kernels::needs_separate_pmin(cfg_.mps.gradient)) ex.p_min_out = pmin;
        ex.p_over_n = store_.data(RealField::PoN);  // scratch of the pnd-weighted form
        if (cfg_.mps.collision) {
            // A pair collides below d_c; a wall face acts on a particle within d_c of the
            // wall-layer line, whose nearest wall particle is then within sqrt(d_c^2 + l0^2/4).
            // 0.2 d_c of margin covers the motion from r* to r^{n+1} (checked below).
            ex.near_flag = near;
            ex.near =
                std::max(dc, std::sqrt(dc * dc + Real(0.25) * d_.l0 * d_.l0)) + Real(0.2) * dc;
        }
        kernels::pressure_gradient(cfg_.mps.gradient, n, xs, ys, p, pmin, nd, kind, cl2, w,
                                   d_.grad_coef, axp, ayp, ex);
        if (cfg_.remedies.corrected_gradient) {
            // First-order consistent gradient (method.md §3.3): the MPS sum times
            // C = [(1/n0) sum w r r^T / r^2]^-1, i.e. grad = (1/d) M^-1 (d/n0) sum. On a full
            // lattice M = I/d and nothing changes; at the free surface M is singular, so only
            // particles whose M is well conditioned (det M above
            // remedies.corrected_gradient_det_min times its lattice value 1/d^2) are corrected.
            const Real* mxx = store_.data(RealField::Mxx);
            const Real* mxy = store_.data(RealField::Mxy);
            const Real* myy = store_.data(RealField::Myy);
            const std::int32_t* surf = store_.data(IntField::Surface);
            const Real det_min = cfg_.remedies.corrected_gradient_det_min / (kDim * kDim);
            // Explicit fma: a loop that vectorises has a scalar remainder, and where the
            // compiler contracts a*b - c*d differently in the two, a particle's result would
            // depend on where the thread's chunk ends (1 against 2 threads differed here).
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
    }
    {
        ScopedTimer tm(times_.corrector);
        const Real inv_rho = -1 / cfg_.rho0, th = theta;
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
    }
    disp2b = d2b;
    shift2 = s2;
}

template void Simulation::gradient_and_corrector<kernels::CubicWeight>(Real,
                                                                       const kernels::CubicWeight&,
                                                                       Real, Real&, Real&);

void Simulation::collide(Real dt, Real disp2b, Real shift2) {
    // Collision (method.md §1.6 step 6) at r^{n+1}, on the particles flagged by the gradient pass.
    ScopedTimer tm(times_.collision);
    const Index n = store_.size();
    const Real dc = cfg_.mps.collision_distance * d_.l0;
    // The flags were set at r*; pairs may have closed by at most 2 |r^{n+1} - r*| since,
    // which must stay below the 0.2 d_c margin, else every particle is visited.
    const bool flags_valid = 4 * shift2 < (Real(0.2) * dc) * (Real(0.2) * dc);
    resort_if_moved(disp2b, RealField::X, RealField::Y);
    Real* x = store_.data(RealField::X);
    Real* y = store_.data(RealField::Y);
    Real* u = store_.data(RealField::U);
    Real* v = store_.data(RealField::V);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const std::int32_t* near = store_.data(IntField::Near);
    targets_.clear();
    for (Index i = 0; i < n; ++i)
        if (kind[i] == kFluid && (!flags_valid || near[i])) targets_.push_back(i);
    Real* du = store_.data(RealField::DU);
    Real* dv = store_.data(RealField::DV);
    collisions_ += kernels::collision(
        n, x, y, u, v, store_.data(RealField::KindR), store_.data(RealField::WallNx),
        store_.data(RealField::WallNy), cells_.view(), dc, cfg_.mps.collision_restitution, du, dv,
        targets_.data(), static_cast<Index>(targets_.size()));
    const Index nt = static_cast<Index>(targets_.size());
    const Index* tg = targets_.data();
#pragma omp parallel for default(none) shared(nt, tg, x, y, u, v, du, dv, dt) schedule(static)
    for (Index k = 0; k < nt; ++k) {
        const Index i = tg[k];
        u[i] += du[i];
        v[i] += dv[i];
        x[i] += dt * du[i];
        y[i] += dt * dv[i];
    }
}

void Simulation::shift_particles(Real dt) {
    // Fickian shifting (Lind et al. 2012, Skillen et al. 2013; method.md §4.3):
    //   dr_i = -A l0 |u_i| dt grad(n)_i / n0, grad n from the density pass at r*.
    // Near the free surface (n* < 0.98 n0) only the component along the surface is kept,
    // dr <- (I - s s^T) dr with s = grad n / |grad n| (Lind 2012), so that particles are not
    // pushed out of the water. The shift is capped at 0.05 l0 per step, and the velocity and
    // the continuity PND are carried to the new position by their gradients (Xu et al. 2009).
    const Index n = store_.size();
    Real* x = store_.data(RealField::X);
    Real* y = store_.data(RealField::Y);
    Real* u = store_.data(RealField::U);
    Real* v = store_.data(RealField::V);
    Real* nc = store_.data(RealField::NC);
    const Real* gnx = store_.data(RealField::GnX);
    const Real* gny = store_.data(RealField::GnY);
    const Real* nd = store_.data(RealField::N);
    const Real* dudx = store_.data(RealField::Dudx);
    const Real* shear = store_.data(RealField::Shear);
    const Real* dvdy = store_.data(RealField::Dvdy);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const Real a = cfg_.remedies.shifting * d_.l0 * dt / d_.n0, cap = Real(0.05) * d_.l0;
    const Real near = Real(0.98) * d_.n0;
    const bool cont = cfg_.remedies.pnd_continuity;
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

void Simulation::hydrostatic_guess() {
    // The implicit solvers start from the last step's pressure; at t = 0 that is the
    // hydrostatic pressure rho0 g (y_top - y) of each water block (0 elsewhere). From p = 0 the
    // relaxed Jacobi iteration of IISPH, which carries information one neighbour per sweep,
    // does not build the pressure of a 30-particle column within its 100 iterations, and the
    // first step compresses the column (4.5 % density error, 0.8 m/s in a still tank).
    Real* p = store_.data(RealField::P);
    const Real* x = store_.data(RealField::X);
    const Real* y = store_.data(RealField::Y);
    const std::int32_t* kind = store_.data(IntField::Kind);
    for (Index i = 0; i < store_.size(); ++i)
        p[i] = kind[i] == kFluid ? cfg_.rho0 * cfg_.g * (water_top(x[i], y[i]) - y[i]) : Real(0);
}

Real Simulation::water_top(Real x, Real y) const {
    // The still-water level of the block that holds (x, y) (its surface layer included), or y.
    Real top = y;
    for (const WaterBlock& b : cfg_.water)
        if (x >= b.x_min && x <= b.x_max && y >= b.y_min && y <= b.y_max + d_.l0)
            top = std::max(top, b.y_max);
    return top;
}

void Simulation::init_continuity_pnd() {
    // The continuity PND starts at the hydrostatic density of each water block,
    // n0 (1 + rho0 g (y_top - y) / B)^(1/gamma), also for the surface layer whose summation
    // density is short of n0 only because its kernel support is cut.
    Real* nc = store_.data(RealField::NC);
    Real* ncs = store_.data(RealField::NCs);
    const Real* x = store_.data(RealField::X);
    const Real* y = store_.data(RealField::Y);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const Real* nsum = store_.data(RealField::N);
    for (Index i = 0; i < store_.size(); ++i) {
        nc[i] = ncs[i] = (cfg_.remedies.pnd_walls && kind[i] == kWall) ? nsum[i] : Real(0);
        if (kind[i] != kFluid) continue;
        const Real top = water_top(x[i], y[i]);
        nc[i] = ncs[i] =
            d_.n0 * std::pow(1 + cfg_.rho0 * cfg_.g * (top - y[i]) / d_.stiffness, 1 / cfg_.gamma);
    }
}

void Simulation::compute_pressure(const Real* xs, const Real* ys) {
    const Index n = store_.size();
    kernels::equation_of_state(
        n, store_.data(RealField::N), store_.data(IntField::Kind), eos_, store_.data(RealField::P),
        store_.data(IntField::Surface),
        cfg_.remedies.pnd_continuity ? store_.data(RealField::NCs) : nullptr);
    if (cfg_.remedies.bulk_viscosity > 0 && steps_ > 0) {
        // <div u>_i at r^n from u^n, computed in the predictor's pass (one step of lag).
        const Real coef = cfg_.rho0 * cfg_.remedies.bulk_viscosity * d_.l0 * d_.c0;
        kernels::bulk_viscous_pressure(
            n, store_.data(IntField::Kind), store_.data(IntField::Surface),
            store_.data(RealField::DivU), coef,
            eos_.clip_negative ? Real(0) : -std::numeric_limits<Real>::infinity(),
            store_.data(RealField::P));
    }
    if (cfg_.remedies.pressure_smoothing > 0 && steps_ > 0) {
        // At r* (xs, ys), with the cell list of the step; the result replaces p.
        Real* p = store_.data(RealField::P);
        Real* tmp = store_.data(RealField::PMin);  // scratch until the gradient pass
        kernels::pressure_smoothing(n, xs, ys, p, store_.data(RealField::KindR),
                                    store_.data(IntField::Surface), cells_.view(), w_,
                                    cfg_.remedies.pressure_smoothing, cfg_.rho0 * cfg_.g, tmp);
        std::copy(tmp, tmp + n, p);
    }
    if (cfg_.remedies.wall_pressure_fluid) {
        // The wall layer takes the fluid's pressure (remedies.wall_pressure = "fluid"), before
        // the dummies copy it. At r*, with the cell list of the step.
        Real* p = store_.data(RealField::P);
        Real* tmp = store_.data(RealField::PMin);  // scratch until the gradient pass
        kernels::wall_pressure_from_fluid(
            n, xs, ys, p, store_.data(RealField::KindR), cells_.view(), w_, cfg_.rho0 * cfg_.g,
            eos_.clip_negative ? Real(0) : -std::numeric_limits<Real>::infinity(), false, tmp);
        std::copy(tmp, tmp + n, p);
    }
    dummy_pressure_from_walls(ys);
}

void Simulation::dummy_pressure_from_walls(const Real* ys) {
    const Index n = store_.size();
    const std::int32_t* id = store_.data(IntField::Id);
    Index max_id = 0;
    for (Index i = 0; i < n; ++i)
        max_id = std::max(max_id, id[i]);
    index_of_id_.assign(static_cast<std::size_t>(max_id) + 1, -1);
#pragma omp parallel for default(none) shared(n, id) schedule(static)
    for (Index i = 0; i < n; ++i)
        index_of_id_[static_cast<std::size_t>(id[i])] = i;
    kernels::dummy_pressure_from_parent(n, store_.data(IntField::Kind),
                                        store_.data(IntField::Parent), index_of_id_.data(), ys,
                                        cfg_.rho0 * cfg_.g, store_.data(RealField::P));
}

void Simulation::raise_failure(const std::string& kind, Index i, const std::string& what,
                               const std::string& hint) const {
    Failure f;
    f.kind = kind;
    f.t = t_;
    f.step = steps_;
    if (i >= 0) {
        f.id = store_.data(IntField::Id)[i];
        f.x = store_.data(RealField::X)[i];
        f.y = store_.data(RealField::Y)[i];
    }
    std::ostringstream os;
    os << what << " at t = " << t_ << " s (step " << steps_ << ")";
    if (i >= 0) os << ", particle " << f.id << " at (" << f.x << ", " << f.y << ") m";
    if (!hint.empty()) os << "; " << hint;
    f.message = os.str();
    throw SimulationFailure(f);
}

void Simulation::check_state() {
    const Index n = store_.size();
    const Real* x = store_.data(RealField::X);
    const Real* y = store_.data(RealField::Y);
    const Real* u = store_.data(RealField::U);
    const Real* v = store_.data(RealField::V);
    const Real* p = store_.data(RealField::P);
    const Real* nd = store_.data(RealField::N);
    const std::int32_t* kind = store_.data(IntField::Kind);
    const std::int32_t* body = store_.data(IntField::Body);
    const std::int32_t* surf = store_.data(IntField::Surface);
    const std::int32_t* id = store_.data(IntField::Id);
    const SceneInfo& s = d_.scene;
    const Real inv_n0 = 1 / d_.n0;
    const bool cont = cfg_.remedies.pnd_continuity;
    const Real* nc = store_.data(RealField::NC);

    Real umax2 = 0, derr = 0;
    Index bad = -1, escaped = 0, worst = -1;
#pragma omp parallel for default(none)                                                   \
    shared(n, x, y, u, v, p, nd, nc, cont, kind, surf, s, inv_n0) reduction(max : umax2, derr, bad) \
    reduction(+ : escaped) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) continue;
        const bool finite = std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(u[i]) &&
                            std::isfinite(v[i]) && std::isfinite(p[i]);
        if (!finite) {
            bad = std::max(bad, i);
            continue;
        }
        umax2 = std::max(umax2, u[i] * u[i] + v[i] * v[i]);
        if (!surf[i]) derr = std::max(derr, std::abs((cont ? nc[i] : nd[i]) * inv_n0 - 1));
        escaped += (x[i] < s.x_lo || x[i] > s.x_hi || y[i] < s.y_lo) ? 1 : 0;
    }
    if (bad >= 0) raise_failure("nan", bad, "non-finite position, velocity or pressure (blow-up)");

    density_error_ = derr;
    peak_density_error_ = std::max(peak_density_error_, derr);
    u_max_ = std::sqrt(umax2);
    if (derr > cfg_.max_density_error) {
        for (Index i = 0; i < n; ++i)
            if (kind[i] == kFluid && !surf[i] &&
                std::abs((cont ? nc[i] : nd[i]) * inv_n0 - 1) == derr)
                worst = i;
        std::ostringstream os;
        os << "density error |n*/n0 - 1| = " << derr
           << " exceeds limits.max_density_error = " << cfg_.max_density_error
           << " (blow-up; lower time.courant or raise eos.sound_speed)";
        raise_failure("density", worst, os.str());
    }
    if (u_max_ >= d_.c0) {
        for (Index i = 0; i < n; ++i)
            if (kind[i] == kFluid && u[i] * u[i] + v[i] * v[i] == umax2) worst = i;
        std::ostringstream os;
        os << "particle speed " << u_max_ << " m/s reached the sound speed c0 = " << d_.c0
           << " m/s (blow-up)";
        raise_failure("velocity", worst, os.str());
    }

    // Gate particles that have risen out of the domain are done: drop them silently.
    std::vector<Index> gone;
    std::vector<std::string> why;
    std::vector<Index> outflow;
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            if (body[i] == 1 && y[i] > s.y_hi) gone.push_back(i);
        }
    }
    if (escaped > 0) {
        for (Index i = 0; i < n; ++i) {
            if (kind[i] != kFluid) continue;
            const bool out = x[i] < s.x_lo || x[i] > s.x_hi || y[i] < s.y_lo;
            if (!out) continue;
            if (cfg_.tank.right == EndKind::Outflow && x[i] > s.x_hi) {
                outflow.push_back(i);
                continue;
            }
            gone.push_back(i);
            const Real top = cfg_.tank.height;
            why.push_back(y[i] < s.y_lo                 ? "through the floor"
                          : x[i] < s.x_lo && y[i] > top ? "over the left wall"
                          : x[i] < s.x_lo               ? "through the left wall"
                          : y[i] > top                  ? "over the right wall"
                                                        : "through the right wall");
        }
    }
    if (!why.empty()) {
        const long total = static_cast<long>(lost_.size() + why.size());
        if (total > cfg_.max_lost_particles) {
            Index first = -1;
            for (Index i : gone)
                if (kind[i] == kFluid) {
                    first = i;
                    break;
                }
            std::ostringstream os;
            os << "fluid particle escaped the tank (" << why.front() << "); " << total
               << " lost in all, limits.max_lost_particles = " << cfg_.max_lost_particles;
            raise_failure("escape", first, os.str());
        }
    }
    if (!gone.empty() || !outflow.empty()) {
        std::vector<Index> all = gone;
        all.insert(all.end(), outflow.begin(), outflow.end());
        std::sort(all.begin(), all.end());
        // Record lost fluid (not gate particles) with where and when.
        std::size_t w = 0;
        for (Index i : gone)
            if (kind[i] == kFluid) lost_.push_back({id[i], t_, x[i], y[i], why[w++]});
        outflow_ += static_cast<long>(outflow.size());
        std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 1);
        for (Index i : all)
            keep[static_cast<std::size_t>(i)] = 0;
        store_.compact(keep);
    }
}

void Simulation::remove_particles(const std::vector<Index>& idx,
                                  const std::vector<std::string>& /*why*/, bool /*outflow*/) {
    if (idx.empty()) return;
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(store_.size()), 1);
    for (Index i : idx)
        keep[static_cast<std::size_t>(i)] = 0;
    store_.compact(keep);
}

}  // namespace wcmps
