// SPDX-License-Identifier: MIT
#include "engine/probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wcmps {

Real probe_depth(const ParticleStore& s, Real xg, Real width, Real l0, DepthMethod method) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const std::int32_t* kind = s.data(IntField::Kind);
    const Real half = Real(0.5) * width;
    std::vector<Real> ys;
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kFluid && std::abs(x[i] - xg) < half) ys.push_back(y[i]);
    if (method == DepthMethod::Volume) return static_cast<Real>(ys.size()) * l0 * l0 / width;
    std::sort(ys.begin(), ys.end());
    Real top = 0;  // surface height reached so far, from the floor at y = 0
    for (const Real yj : ys) {
        if (yj - Real(0.5) * l0 > top + l0) break;  // a gap of more than one spacing
        top = std::max(top, yj + Real(0.5) * l0);
    }
    return top;
}

Real probe_wall_pressure(const ParticleStore& s, WallSide wall, Real length, Real yc, Real d,
                         Real l0, PressureSource source) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* p = s.data(RealField::P);
    const std::int32_t* kind = s.data(IntField::Kind);
    const std::int32_t* body = s.data(IntField::Body);
    const Real face = wall == WallSide::Left ? Real(0) : length;
    const Real wall_x = wall == WallSide::Left ? -Real(0.5) * l0 : length + Real(0.5) * l0;
    Real sum = 0;
    int count = 0;
    for (Index i = 0; i < s.size(); ++i) {
        if (std::abs(y[i] - yc) > Real(0.5) * d) continue;
        const bool take =
            source == PressureSource::Wall
                ? (kind[i] == kWall && body[i] == 0 && std::abs(x[i] - wall_x) < Real(0.25) * l0)
                : (kind[i] == kFluid && std::abs(x[i] - face) <= 2 * l0);
        if (take) {
            sum += p[i];
            ++count;
        }
    }
    return count > 0 ? sum / count : Real(0);
}

Real probe_front(const ParticleStore& s, Real l0) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const std::int32_t* kind = s.data(IntField::Kind);
    Real xmax = -std::numeric_limits<Real>::infinity();
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kFluid) xmax = std::max(xmax, x[i]);
    if (!std::isfinite(xmax)) return 0;
    const Real r2 = (Real(1.5) * l0) * (Real(1.5) * l0);
    // Look at a band behind the leading particle, widening it if every particle in it is
    // isolated (a cloud of spray).
    for (Real band = 10 * l0;; band *= 4) {
        std::vector<std::pair<Real, Real>> c;
        for (Index i = 0; i < s.size(); ++i)
            if (kind[i] == kFluid && x[i] > xmax - band) c.emplace_back(x[i], y[i]);
        std::sort(c.begin(), c.end(),
                  [](const auto& a, const auto& b) { return a.first > b.first; });
        for (std::size_t k = 0; k < c.size(); ++k) {
            if (c[k].first < xmax - band + Real(1.5) * l0) break;  // neighbours may lie outside
            for (std::size_t m = 0; m < c.size(); ++m) {
                if (m == k) continue;
                const Real dx = c[m].first - c[k].first, dy = c[m].second - c[k].second;
                if (dx * dx + dy * dy < r2) return c[k].first;
            }
        }
        if (c.size() == static_cast<std::size_t>(std::count(kind, kind + s.size(), kFluid)))
            return xmax;  // every fluid particle is isolated
    }
}

Real probe_bore(const ParticleStore& s, Real width, Real threshold, Real l0) {
    const Real* x = s.data(RealField::X);
    const std::int32_t* kind = s.data(IntField::Kind);
    Real xmax = 0;
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kFluid) xmax = std::max(xmax, x[i]);
    const auto nb = static_cast<std::size_t>(xmax / width) + 2;
    std::vector<Real> depth(nb, 0);
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kFluid && x[i] >= 0)
            depth[static_cast<std::size_t>(x[i] / width)] += l0 * l0 / width;
    for (std::size_t k = nb - 1; k-- > 0;) {
        if (depth[k] > threshold) {
            const Real a = depth[k], b = depth[k + 1];
            const Real f = a > b ? (a - threshold) / (a - b) : 0;
            return (static_cast<Real>(k) + Real(0.5) + f) * width;
        }
    }
    return 0;
}

Profile probe_surface_profile(const ParticleStore& s, Real x_min, Real x_max, Real width, Real l0) {
    const Real* x = s.data(RealField::X);
    const std::int32_t* kind = s.data(IntField::Kind);
    const auto nb = static_cast<std::size_t>(std::max<Real>(1, std::ceil((x_max - x_min) / width)));
    Profile p;
    p.value.assign(nb, 0);
    for (std::size_t k = 0; k < nb; ++k)
        p.coord.push_back(x_min + (static_cast<Real>(k) + Real(0.5)) * width);
    const Real end = x_min + static_cast<Real>(nb) * width;
    for (Index i = 0; i < s.size(); ++i) {
        if (kind[i] != kFluid || x[i] < x_min || x[i] >= end) continue;
        p.value[static_cast<std::size_t>((x[i] - x_min) / width)] += l0 * l0 / width;
    }
    return p;
}

Profile probe_velocity_profile(const ParticleStore& s, Real xg, Real width, Real l0) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* u = s.data(RealField::U);
    const std::int32_t* kind = s.data(IntField::Kind);
    std::vector<Real> sum, count;
    for (Index i = 0; i < s.size(); ++i) {
        if (kind[i] != kFluid || std::abs(x[i] - xg) >= Real(0.5) * width || y[i] < 0) continue;
        const auto k = static_cast<std::size_t>(y[i] / l0);
        if (k >= sum.size()) {
            sum.resize(k + 1, 0);
            count.resize(k + 1, 0);
        }
        sum[k] += u[i];
        count[k] += 1;
    }
    Profile p;
    for (std::size_t k = 0; k < sum.size(); ++k)
        if (count[k] > 0) {
            p.coord.push_back((static_cast<Real>(k) + Real(0.5)) * l0);
            p.value.push_back(sum[k] / count[k]);
        }
    return p;
}

MechanicalEnergy fluid_energy(const ParticleStore& s, Real particle_mass, Real g) {
    const Real* y = s.data(RealField::Y);
    const Real* u = s.data(RealField::U);
    const Real* v = s.data(RealField::V);
    const std::int32_t* kind = s.data(IntField::Kind);
    Real k = 0, h = 0;
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kFluid) {
            k += u[i] * u[i] + v[i] * v[i];
            h += y[i];
        }
    return {Real(0.5) * particle_mass * k, particle_mass * g * h};
}

ProbeSet::ProbeSet(const CaseConfig& c, const SceneInfo& scene)
    : l0_(c.spacing), length_(scene.length), mass_(c.rho0 * c.spacing * c.spacing), g_(c.g) {
    for (ProbeConfig p : c.probes) {
        if (p.width <= 0) p.width = 4 * l0_;
        if (p.kind == ProbeKind::SurfaceProfile && p.x_max < 0) p.x_max = length_;
        (p.is_profile() ? profiles_ : series_).push_back(p);
    }
}

std::vector<std::string> ProbeSet::columns() const {
    std::vector<std::string> cols{"t_s"};
    for (const ProbeConfig& p : series_) {
        switch (p.kind) {
            case ProbeKind::Depth:
                cols.push_back(p.name + "_depth_m");
                break;
            case ProbeKind::WallPressure:
                cols.push_back(p.name + "_pressure_Pa");
                break;
            case ProbeKind::Front:
            case ProbeKind::Bore:
                cols.push_back(p.name + "_x_m");
                break;
            case ProbeKind::ColumnHeight:
                cols.push_back(p.name + "_height_m");
                break;
            case ProbeKind::SurfaceProfile:
            case ProbeKind::VelocityProfile:
                break;  // not time series
        }
    }
    cols.emplace_back("E_kin_J_per_m");
    cols.emplace_back("E_pot_J_per_m");
    return cols;
}

std::vector<Real> ProbeSet::evaluate(const ParticleStore& s) const {
    std::vector<Real> out;
    out.reserve(series_.size());
    for (const ProbeConfig& p : series_) {
        switch (p.kind) {
            case ProbeKind::Depth:
                out.push_back(probe_depth(s, p.x, p.width, l0_, p.method));
                break;
            case ProbeKind::WallPressure:
                out.push_back(
                    probe_wall_pressure(s, p.wall, length_, p.y, p.diameter, l0_, p.source));
                break;
            case ProbeKind::Front:
                out.push_back(probe_front(s, l0_));
                break;
            case ProbeKind::Bore:
                out.push_back(probe_bore(s, p.width, p.threshold, l0_));
                break;
            case ProbeKind::ColumnHeight: {
                const Real xg =
                    p.wall == WallSide::Left ? Real(0.5) * p.width : length_ - Real(0.5) * p.width;
                out.push_back(probe_depth(s, xg, p.width, l0_, p.method));
                break;
            }
            case ProbeKind::SurfaceProfile:
            case ProbeKind::VelocityProfile:
                break;
        }
    }
    const MechanicalEnergy e = fluid_energy(s, mass_, g_);
    out.push_back(e.kinetic);
    out.push_back(e.potential);
    return out;
}

Profile ProbeSet::evaluate_profile(const ProbeConfig& p, const ParticleStore& s) const {
    if (p.kind == ProbeKind::SurfaceProfile)
        return probe_surface_profile(s, p.x_min, p.x_max, p.width, l0_);
    return probe_velocity_profile(s, p.x, p.width, l0_);
}

std::pair<std::string, std::string> ProbeSet::profile_columns(const ProbeConfig& p) const {
    if (p.kind == ProbeKind::SurfaceProfile) return {"x_m", "depth_m"};
    return {"y_m", "u_m_per_s"};
}

}  // namespace wcmps
