// SPDX-License-Identifier: MIT
#include "engine/simulation.hpp"

#include "engine/solvers/solver.hpp"
#include "engine/stop.hpp"
#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace wcmps {

Simulation::Simulation(const CaseConfig& cfg) : st_(cfg) {
    derive();
    poll_stop("the set-up");
    const SceneInfo& s = st_.d.scene;
    st_.grid =
        CellGrid(s.grid_x0, s.grid_y0, s.grid_x1, s.grid_y1, st_.d.cell_size, CellOrder::Morton);
    st_.sort_cells(st_.store.data(RealField::X), st_.store.data(RealField::Y), false);
    solver_->start(st_);
    backup_.copy_state_from(st_.store);
}

Simulation::~Simulation() = default;

void Simulation::derive() {
    const CaseConfig& cfg = st_.cfg;
    Derived& d = st_.d;
    d.l0 = cfg.spacing;
    // The method's weights and lattice constants (re, n0, lambda, ...): its solver's.
    solver_ = make_solver(cfg, d);
    d.c0 = sound_speed(cfg);
    d.c0_derived = !cfg.sound_speed;
    d.stiffness = cfg.rho0 * d.c0 * d.c0 / cfg.gamma;
    d.hydro_pnd = d.n0 * cfg.g / (d.c0 * d.c0);
    d.kappa = kernels::lattice_compression_exponent(kernels::CubicWeight(d.re), d.l0);
    // The implicit methods are incompressible: their lattice starts uncompressed.
    CaseConfig scene_cfg = cfg;
    if (!solver_->weakly_compressible()) scene_cfg.hydrostatic_init = false;
    d.scene = build_scene(scene_cfg, d.re, d.stiffness, d.kappa, st_.store);
    // The cell list is built at r^n and reused at r* and r^{n+1}: a skin s allows each particle
    // to move s/2 per step before a re-sort (a full sort of every field). WC-MPS moves a
    // particle u dt = C l0 u / c0 per step, about 0.14 C l0 at the dam break's 2 sqrt(gH) and
    // c0 = 35 m/s, and a spray particle up to twice that: s = 0.4 C l0 keeps it within s/2,
    // and no less than 0.1 l0 (the skin of C <= 0.25). At C = 0.6 a skin of 0.1 l0 re-sorted
    // nearly twice per step.
    d.skin =
        std::max(Real(0.1), cfg.method == Method::Wcmps ? Real(0.4) * cfg.courant : Real(0)) * d.l0;
    d.cell_size = solver_->reach() + d.skin;
    // The implicit methods have no acoustic limit (method.md §3.1, §5: CFL on u_max only).
    d.dt_acoustic = acoustic_dt(cfg);
    d.dt_body = body_force_dt(cfg);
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
    const std::int32_t* kind = st_.store.data(IntField::Kind);
    Index c = 0;
    for (Index i = 0; i < st_.store.size(); ++i)
        c += kind[i] == static_cast<std::int32_t>(k);
    return c;
}

std::string Simulation::save_state() const {
    // Doubles are written with enough digits to be read back exactly (nlohmann::json).
    nlohmann::json lost = nlohmann::json::array();
    for (const LostParticle& p : lost_)
        lost.push_back({p.id, p.t, p.x, p.y, p.reason});
    const nlohmann::json j = {
        {"t", st_.t},
        {"steps", st_.steps},
        {"dt", dt_},
        {"dt_min", dt_min_},
        {"dt_max_seen", dt_max_seen_},
        {"dt_scale", st_.dt_scale},
        {"u_max", u_max_},
        {"nut_max", st_.nut_max},
        {"density_error", density_error_},
        {"peak_density_error", peak_density_error_},
        {"collisions", st_.collisions},
        {"resorts", st_.resorts},
        {"outflow", outflow_},
        {"gate_removed", gate_removed_},
        {"lost", lost},
        {"solver",
         {st_.solver.solves, st_.solver.iterations, st_.solver.max_iterations,
          st_.solver.last_residual, st_.solver.max_residual, st_.solver.not_converged,
          st_.solver.fallbacks, st_.solver.rows, st_.solver.retries}},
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
    for (Index i = 0; i < st_.store.size(); ++i)
        nb_case += st_.store.data(IntField::Kind)[i] != kFluid ? 1 : 0;
    if (nf != fluid || (nb != nb_case && !j.at("gate_removed").get<bool>() &&
                        !(st_.cfg.gate.enabled && nb < nb_case)))
        throw std::runtime_error("the checkpoint's particles (" + std::to_string(nf) + " fluid, " +
                                 std::to_string(nb) + " boundary) do not fit this case (" +
                                 std::to_string(nb_case) + " boundary)");
    st_.store.copy_state_from(particles);
    restore_scalars(j);
    backup_.copy_state_from(st_.store);
    backup_time_ = st_.t;
    backup_step_ = st_.steps;
}

void Simulation::restore_scalars(const nlohmann::json& j) {
    st_.t = j.at("t").get<Real>();
    st_.steps = j.at("steps").get<long>();
    dt_ = j.at("dt").get<Real>();
    dt_min_ = j.at("dt_min").get<Real>();
    dt_max_seen_ = j.at("dt_max_seen").get<Real>();
    st_.dt_scale = j.value("dt_scale", Real(1));  // absent in checkpoints before iisph.retries
    u_max_ = j.at("u_max").get<Real>();
    st_.nut_max = j.at("nut_max").get<Real>();
    density_error_ = j.at("density_error").get<Real>();
    peak_density_error_ = j.at("peak_density_error").get<Real>();
    st_.collisions = j.at("collisions").get<long long>();
    st_.resorts = j.at("resorts").get<long>();
    outflow_ = j.at("outflow").get<long>();
    gate_removed_ = j.at("gate_removed").get<bool>();
    lost_.clear();
    for (const auto& e : j.at("lost"))
        lost_.push_back({e[0].get<std::int32_t>(), e[1].get<Real>(), e[2].get<Real>(),
                         e[3].get<Real>(), e[4].get<std::string>()});
    const auto& s = j.at("solver");
    st_.solver = {s[0].get<long>(),   s[1].get<long long>(), s[2].get<int>(),
                  s[3].get<double>(), s[4].get<double>(),    s[5].get<long>(),
                  s[6].get<long>(),   s[7].get<long>(),      s.size() > 8 ? s[8].get<long>() : 0};
}

Real Simulation::next_dt() const {
    // method.md §1.8: the minimum of the acoustic, advective, viscous and body-force limits.
    const Real l0 = st_.d.l0;
    Real dt = std::min({st_.d.dt_acoustic, st_.d.dt_body, st_.cfg.dt_max});
    const Real u = std::max(u_max_, st_.gate_velocity(st_.t));
    if (u > 0) dt = std::min(dt, st_.cfg.courant * l0 / u);
    const Real nu = st_.cfg.nu + st_.nut_max;
    if (nu > 0) dt = std::min(dt, Real(0.125) * l0 * l0 / nu);
    dt *= st_.dt_scale;  // < 1 only for IISPH after a stalled pressure iteration
    // Land exactly on time.end and on the output times. The implicit methods take the last
    // stretch in two equal steps when it is shorter than two steps, so that no step is
    // shorter than half the CFL step: their pressure removes the whole density error within
    // one step, so it grows as 1/dt^2 and the velocity it gives as 1/dt. A 2.5 us step that
    // landed on an output time threw the Martin & Moyce front (IISPH, a/20) from 0.7 to
    // 4.6 m/s with 15.7 MPa, where the 1 ms steps before had 0.4 kPa. WC-MPS keeps the plain
    // landing (its pressure is the equation of state's, independent of dt).
    const bool split = !solver_->weakly_compressible();
    const auto land = [&](Real gap) {
        if (gap < dt * (1 + 1e-9)) return gap;
        if (split && gap < 2 * dt) return Real(0.5) * gap;
        return dt;
    };
    const Real left = st_.cfg.t_end - st_.t;
    if (left > 0) dt = land(left);
    const Real to_stop = stop_ - st_.t;
    if (to_stop > 1e-12) dt = land(to_stop);
    return dt;
}

void Simulation::step() {
    if (!st_.interruptible) {
        advance();
        return;
    }
    // A long step may be stopped in the middle (engine/stop.hpp): its start is kept, and the
    // particles and the scalar state return to it, so that the state is that of the last
    // complete step (the one a checkpoint then holds).
    step_start_.copy_state_from(st_.store);
    const nlohmann::json start = nlohmann::json::parse(save_state());
    try {
        advance();
    } catch (const StopRequested&) {
        st_.store.copy_state_from(step_start_);
        restore_scalars(start);
        throw;
    }
}

void Simulation::remove_instant_gate() {
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(st_.store.size()), 1);
    const std::int32_t* body = st_.store.data(IntField::Body);
    for (Index i = 0; i < st_.store.size(); ++i)
        if (body[i] == 1) keep[static_cast<std::size_t>(i)] = 0;
    st_.store.compact(keep);
    gate_removed_ = true;
}

void Simulation::advance() {
    // The last good state is kept every kBackupInterval steps: a copy per step would cost 5 %
    // of a step at 10^4 particles, and a state a few steps old diagnoses a blow-up as well.
    if (keep_backup_ && st_.steps % kBackupInterval == 0) {
        backup_.copy_state_from(st_.store);
        backup_time_ = st_.t;
        backup_step_ = st_.steps;
    }
    const Real dt_next = next_dt();
    const GateConfig& gate = st_.cfg.gate;
    if (gate.enabled && gate.instant && !gate_removed_ && st_.t >= gate.lift_start)
        remove_instant_gate();
    const Real dt = solver_->step(st_, dt_next);
    st_.t += dt;
    ++st_.steps;
    dt_ = dt;
    dt_min_ = st_.steps == 1 ? dt : std::min(dt_min_, dt);
    dt_max_seen_ = std::max(dt_max_seen_, dt);
    ScopedTimer tm(st_.times.checks);
    remove_escaped(check_fields());
}

Index Simulation::check_fields() {
    const Index n = st_.store.size();
    const Real* x = st_.store.data(RealField::X);
    const Real* y = st_.store.data(RealField::Y);
    const Real* u = st_.store.data(RealField::U);
    const Real* v = st_.store.data(RealField::V);
    const Real* p = st_.store.data(RealField::P);
    const Real* nd = st_.store.data(RealField::N);
    const std::int32_t* kind = st_.store.data(IntField::Kind);
    const std::int32_t* surf = st_.store.data(IntField::Surface);
    const SceneInfo& s = st_.d.scene;
    const Real inv_n0 = 1 / st_.d.n0;
    const bool cont = st_.cfg.remedies.pnd_continuity;
    const Real* nc = st_.store.data(RealField::NC);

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
    if (bad >= 0)
        st_.raise_failure("nan", bad, "non-finite position, velocity or pressure (blow-up)");

    density_error_ = derr;
    peak_density_error_ = std::max(peak_density_error_, derr);
    u_max_ = std::sqrt(umax2);
    if (derr > st_.cfg.max_density_error) {
        for (Index i = 0; i < n; ++i)
            if (kind[i] == kFluid && !surf[i] &&
                std::abs((cont ? nc[i] : nd[i]) * inv_n0 - 1) == derr)
                worst = i;
        std::ostringstream os;
        os << "density error |n*/n0 - 1| = " << derr
           << " exceeds limits.max_density_error = " << st_.cfg.max_density_error
           << " (blow-up; lower time.courant or raise eos.sound_speed)";
        st_.raise_failure("density", worst, os.str());
    }
    if (u_max_ >= st_.d.c0) {
        for (Index i = 0; i < n; ++i)
            if (kind[i] == kFluid && u[i] * u[i] + v[i] * v[i] == umax2) worst = i;
        std::ostringstream os;
        os << "particle speed " << u_max_ << " m/s reached the sound speed c0 = " << st_.d.c0
           << " m/s (blow-up)";
        st_.raise_failure("velocity", worst, os.str());
    }
    return escaped;
}

void Simulation::remove_escaped(Index escaped) {
    const Index n = st_.store.size();
    const Real* x = st_.store.data(RealField::X);
    const Real* y = st_.store.data(RealField::Y);
    const std::int32_t* kind = st_.store.data(IntField::Kind);
    const std::int32_t* body = st_.store.data(IntField::Body);
    const std::int32_t* id = st_.store.data(IntField::Id);
    const SceneInfo& s = st_.d.scene;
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
            if (st_.cfg.tank.right == EndKind::Outflow && x[i] > s.x_hi) {
                outflow.push_back(i);
                continue;
            }
            gone.push_back(i);
            const Real top = st_.cfg.tank.height;
            why.push_back(y[i] < s.y_lo                 ? "through the floor"
                          : x[i] < s.x_lo && y[i] > top ? "over the left wall"
                          : x[i] < s.x_lo               ? "through the left wall"
                          : y[i] > top                  ? "over the right wall"
                                                        : "through the right wall");
        }
    }
    if (!why.empty()) {
        const long total = static_cast<long>(lost_.size() + why.size());
        if (total > st_.cfg.max_lost_particles) {
            Index first = -1;
            for (Index i : gone)
                if (kind[i] == kFluid) {
                    first = i;
                    break;
                }
            std::ostringstream os;
            os << "fluid particle escaped the tank (" << why.front() << "); " << total
               << " lost in all, limits.max_lost_particles = " << st_.cfg.max_lost_particles;
            st_.raise_failure("escape", first, os.str());
        }
    }
    if (!gone.empty() || !outflow.empty()) {
        std::vector<Index> all = gone;
        all.insert(all.end(), outflow.begin(), outflow.end());
        std::sort(all.begin(), all.end());
        // Record lost fluid (not gate particles) with where and when.
        std::size_t w = 0;
        for (Index i : gone)
            if (kind[i] == kFluid) lost_.push_back({id[i], st_.t, x[i], y[i], why[w++]});
        outflow_ += static_cast<long>(outflow.size());
        std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 1);
        for (Index i : all)
            keep[static_cast<std::size_t>(i)] = 0;
        st_.store.compact(keep);
    }
}

}  // namespace wcmps
