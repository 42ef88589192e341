// SPDX-License-Identifier: MIT
#include "engine/analysis/probes.hpp"

#include "engine/analysis/body_sensor.hpp"
#include "engine/analysis/loads.hpp"
#include "engine/scene/solids.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wcmps {

Real probe_depth(const ParticleStore& s, Real xg, Real width, Real length, Real l0,
                 DepthMethod method, Real bed) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const std::int32_t* kind = s.data(IntField::Kind);
    const Real half = Real(0.5) * width;
    std::vector<Real> ys;
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kFluid && std::abs(x[i] - xg) < half) ys.push_back(y[i]);
    if (method == DepthMethod::Volume) {
        // The water area in the strip over the strip's width in the water: a strip reaching
        // past a wall face holds water on its inner part only, and dividing by the full width
        // read half the depth at the wall (x = L of a 1.5 m tank: 0.165 m for 0.334 m).
        const Real w = std::min(xg + half, length) - std::max(xg - half, Real(0));
        return w > 0 ? static_cast<Real>(ys.size()) * l0 * l0 / w : Real(0);
    }
    // The surface method needs no width: the strip's particles all lie in the water anyway.
    std::sort(ys.begin(), ys.end());
    Real top = bed;  // surface height reached so far, from the bed (the floor: y = 0)
    for (const Real yj : ys) {
        if (bed > 0 && yj < bed) continue;
        if (yj - Real(0.5) * l0 > top + l0) break;  // a gap of more than one spacing
        top = std::max(top, yj + Real(0.5) * l0);
    }
    return top - bed;
}

SensorFace sensor_face(WallSide wall, Real length, Real top, Real yc, Real d) {
    SensorFace f;
    f.face = wall == WallSide::Left ? Real(0) : length;
    f.y_lo = std::clamp(yc - Real(0.5) * d, Real(0), top);
    f.y_hi = std::clamp(yc + Real(0.5) * d, Real(0), top);
    return f;
}

// The fluid's pressure on the wall (source = "fluid").
//
// What it measures: the mean over its face of the pressure the water exerts on the wall. The
// particles' pressures are samples of that field at the particle centres, none of which lies
// on the face (the nearest column of fluid is l0/2 from it), so the field is interpolated onto
// points of the face, as the pressure gauges of SPH codes do (e.g. DualSPHysics): a
// Shepard-normalised kernel sum of the fluid particles around each point,
//   p_k = sum_f w_fk (p_f + rho0 g (y_f - y_k)) / sum_f w_fk,                              (1)
// with the hydrostatic correction of the wall-pressure extrapolation of Adami, Hu & Adams
// (2012, J. Comput. Phys. 231, eq. 27: p_w = sum_f (p_f + rho_f (g - a_w).(r_w - r_f)) w_wf /
// sum_f w_wf; here for a wall at rest and rho_f = rho0, which the weakly compressible fluid
// departs from by < 1 %: gH/c0^2 = 0.5 % at H = 0.6 m, c0 = 35 m/s).
//
// Why (1), at the face itself:
// - The support of a face point is one-sided (fluid on one side of the wall only), so a plain
//   Shepard mean sum w p_f / sum w is the pressure at the support's centroid: 0.9 l0 into the
//   fluid at re = 4 l0 and, near the floor or the surface, above or below the point (0.56 l0
//   above a point 0.5 l0 above the floor). The correction p_f + rho0 g (y_f - y_k) carries each
//   sample to the point's height along the hydrostatic gradient. Horizontally no correction is
//   needed to first order: at a vertical wall at rest the normal momentum balance gives
//   dp/dx = rho (g - Du/Dt).n = 0 (g is vertical, u.n = 0 on the wall). So (0, -rho0 g), the
//   gradient (1) assumes, is the field's own gradient at a wall at rest; (1) is exact for a
//   hydrostatic field (to round-off) whatever the particle positions, and otherwise off by the
//   curvature of p times the mean of r^2 over the support. Along the wall, where an impact makes
//   dp/dy differ from -rho0 g, the error is that departure times the vertical offset of the
//   support's centroid: zero on a lattice away from the floor and the surface (symmetric
//   support); at the floor dp/dy = -rho0 g again (the floor is a wall at rest too), so the
//   corner, where the floor cuts the support, is first-order exact as well.
// - A point offset into the fluid would have a full support, but would read the pressure there,
//   not on the wall, and near the floor its support would still be cut.
// Kernel and radius: the engine's weight (1 - r/re)^3 (Shakibaeinia & Jin 2010; finite at
// r = 0, so a particle at the point is no singularity) with re = mps.re l0 (4 l0 by default)
// whatever the solver, so that a case measures with one sensor under every solver. The
// particle pressures are themselves kernel estimates over re (the number density); a smaller
// support averages fewer particles: re = 2 l0 raised the noise of the Zhou sensor by 12 %. A
// face point next to a fluid lattice sees about 25 particles (half of a full support's 50).
// Limits, measured on the Zhou case (tests/engine/analysis/probes_physics_test.cpp): where the flow
// turns up the wall, p falls away from it (its curvature) and (1) reads about 90 Pa (3 %) below the
// fluid's profile extrapolated to the wall (and 140 Pa below the wall layer's own pressure); a
// fit p = a + c dx^2 (the curvature, with the zero normal gradient) recovered 30 Pa of the 140
// and raised the noise by 9 %, and is not used. In a
// sheet thinner than the support whose particles are all free-surface particles (p = 0 by the
// free-surface rule) the fluid carries no pressure, and (1) reads none.
// The free surface: above the surface (1) extrapolates the hydrostatic gradient to negative
// pressure; the reading of a point is therefore at least min(0, the lowest p_f of its support):
// 0 Pa above the water, and negative only where the fluid itself carries tension (with
// mps.clip_negative = false). With the gauge-pressure free surface p = 0 this makes (1) exact
// for a hydrostatic column also on a face that straddles the surface.
// A dry point (no fluid particle within re) reads 0 Pa: the gauge pressure of air on a dry
// wall, and what a sensor above the water reads.
// The face average: the midpoint rule at kSensorPointsPerL0 = 4 points per l0, exact for a
// linear field. (1) varies on the scale of the particle spacing (the weights of the nearest
// particles change over l0): on the Zhou case (l0 = 0.01 m, 0-1.5 s, readings up to 4 kPa) 4
// points per l0 and 16 differ by at most 0.4 Pa (rms 0.06 Pa), at l0 = 0.02 m by at most 1.2 Pa.
// A sensor of diameter 0 is one point.
// Cost: one pass over the particles (the fluid inside the face's bounding box grown by re: a
// compare of kind, x and y each), then n x m kernel evaluations for n points and m candidates
// (m ~ re/l0 columns x (D + 2 re)/l0 rows; the Zhou sensor at l0 = 0.01 m: n = 36, m ~ 70).
// Measured for the Zhou sensor on a wet wall, one thread: 0.011 ms per evaluation at N = 10^4
// (l0 = 0.01 m), 0.9 ms at N = 10^6 (l0 = 0.85 mm; the wall-layer average 0.33 ms, a depth gauge
// 0.7 ms), against about 170 ms for a step of 10^6 particles on two threads.
Real probe_wall_pressure(const ParticleStore& s, const SensorFace& f, Real l0, Real re,
                         Real rho0_g) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* p = s.data(RealField::P);
    const std::int32_t* kind = s.data(IntField::Kind);
    struct Candidate {
        Real dx2, y, p;  // squared distance to the face [m^2], height [m], pressure [Pa]
    };
    std::vector<Candidate> c;
    const Real lo = f.y_lo - re, hi = f.y_hi + re;
    for (Index i = 0; i < s.size(); ++i) {
        const Real dx = x[i] - f.face;
        if (kind[i] == kFluid && std::abs(dx) < re && y[i] > lo && y[i] < hi)
            c.push_back({dx * dx, y[i], p[i]});
    }
    if (c.empty()) return 0;
    const Real span = f.y_hi - f.y_lo;
    // Points at spacing <= l0 / kSensorPointsPerL0; the 1e-9 keeps a face of an exact multiple
    // of that spacing, as its ends round (0.21 - 0.19 = 0.0200000000000000018 m), from one more.
    const int n =
        std::max(1, static_cast<int>(std::ceil(span * kSensorPointsPerL0 / l0 - Real(1e-9))));
    const Real h = span / n, re2 = re * re, inv_re = 1 / re;
    Real sum = 0;
    for (int k = 0; k < n; ++k) {
        const Real yk = f.y_lo + (k + Real(0.5)) * h;
        Real num = 0, den = 0, least = 0;  // least: min(0, min_f p_f) [Pa]
        for (const Candidate& q : c) {
            const Real dy = q.y - yk, r2 = q.dx2 + dy * dy;
            if (r2 >= re2) continue;
            const Real t = 1 - std::sqrt(r2) * inv_re, w = t * t * t;
            num += w * (q.p + rho0_g * dy);
            den += w;
            least = std::min(least, q.p);
        }
        if (den > 0) sum += std::max(num / den, least);  // a dry point adds 0 Pa
    }
    return sum / n;
}

// The wall pressure sensor (source = "wall", the default): the pressure the wall layer carries,
// the one the fluid feels from the wall (its particles enter the fluid's pressure gradient,
// method.md §1.7). The wall-layer particles of a side wall sit on one column at the lattice
// heights y_j = (j + 1/2) l0, and the corner particle of the layer at y = -l0/2 closes it at the
// floor. Their pressures are samples of the wall pressure along the wall; the sensor reads the
// mean over its face [y_lo, y_hi] of the piecewise-linear interpolant through them,
//   p_face = (1 / (y_hi - y_lo)) int_{y_lo}^{y_hi} p(y) dy,                                  (2)
// integrated exactly segment by segment, and p(y_c) for a point sensor. So a face of any size
// reads the field it covers, between the two particles around it when it is shorter than l0
// (the average of the particle centres inside it read exactly 0 Pa when no centre fell inside:
// a 4 mm sensor at l0 = 10 mm). A face of many l0 weighs its particles as the trapezoidal rule
// does: on the Zhou sensor (9 l0) the reading differs from the plain mean of the 9 to 10
// centres inside it by end weights only (tests/engine/analysis/probes_physics_test.cpp).
// Above the top particle and below the corner particle the interpolant is held constant.
// Reading the fluid interpolated onto the face instead (source = "fluid", probe_wall_pressure)
// misses the impact: a sheet of free-surface particles (p = 0) runs up the wall in front of the
// sensor while the wall layer's own number density registers it, and the one-sided support
// averages the fall of p away from the wall: on the Zhou case 330-450 Pa lower during the
// impact and a low-passed RMSE against the experiment of 947 Pa instead of 764 Pa.
// Cost: one pass over the particles to collect the wall's column (about H/l0 particles), a sort
// of it and the integral: 0.33 ms per evaluation at 10^6 particles, one thread.
Real probe_wall_layer_pressure(const ParticleStore& s, const SensorFace& f, Real l0) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* p = s.data(RealField::P);
    const std::int32_t* kind = s.data(IntField::Kind);
    const std::int32_t* body = s.data(IntField::Body);
    const Real wall_x = f.face + (f.face > 0 ? Real(0.5) : Real(-0.5)) * l0;
    std::vector<std::pair<Real, Real>> col;  // (y_j, p_j) of the wall layer's column
    for (Index i = 0; i < s.size(); ++i)
        if (kind[i] == kWall && body[i] == 0 && std::abs(x[i] - wall_x) < Real(0.25) * l0)
            col.emplace_back(y[i], p[i]);
    return interpolant_mean(col, f.y_lo, f.y_hi);
}

Real interpolant_mean(std::vector<std::pair<Real, Real>>& samples, Real lo, Real hi) {
    if (samples.empty()) return 0;
    std::vector<std::pair<Real, Real>>& col = samples;
    std::sort(col.begin(), col.end());
    // The interpolant at t, constant beyond the outermost samples.
    const auto value = [&col](Real t) {
        if (t <= col.front().first) return col.front().second;
        if (t >= col.back().first) return col.back().second;
        const auto up = std::upper_bound(col.begin(), col.end(), std::pair<Real, Real>{t, -1e300});
        const auto down = up - 1;
        const Real a = (t - down->first) / (up->first - down->first);
        return down->second + a * (up->second - down->second);
    };
    if (!(hi > lo)) return value(lo);
    // Breakpoints: the interval's ends and every sample between them; on each piece the
    // interpolant is linear, so its integral is the mean of the end values times the length.
    std::vector<Real> t{lo};
    for (const auto& [tj, pj] : col)
        if (tj > lo && tj < hi) t.push_back(tj);
    t.push_back(hi);
    Real integral = 0;
    for (std::size_t k = 0; k + 1 < t.size(); ++k)
        integral += Real(0.5) * (value(t[k]) + value(t[k + 1])) * (t[k + 1] - t[k]);
    return integral / (hi - lo);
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
    : l0_(c.spacing),
      length_(scene.length),
      mass_(c.rho0 * c.spacing * c.spacing),
      g_(c.g),
      top_(c.tank.height),
      re_(c.mps.re * c.spacing),
      rho0_g_(c.rho0 * c.g) {
    for (ProbeConfig p : c.probes) {
        if (p.width <= 0) p.width = 4 * l0_;
        if (p.kind == ProbeKind::SurfaceProfile && p.x_max < 0) p.x_max = length_;
        (p.is_profile() ? profiles_ : series_).push_back(p);
    }
    for (const BodyInfo& b : scene.bodies)
        if (b.id >= scene::kFirstSolidBody) loaded_.push_back(b);
    faces_ = scene.faces;
    patch_of_id_ = patches_by_id(faces_);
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
    for (const BodyInfo& b : loaded_) {
        cols.push_back(b.name + "_Fx_N_per_m");
        cols.push_back(b.name + "_Fy_N_per_m");
        cols.push_back(b.name + "_Mz_Nm_per_m");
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
                out.push_back(probe_depth(s, p.x, p.width, length_, l0_, p.method, p.bed));
                break;
            case ProbeKind::WallPressure:
                if (!p.solid.empty()) {
                    out.push_back(probe_body_pressure(s, p, l0_, re_, rho0_g_));
                    break;
                }
                out.push_back(p.source == PressureSource::Wall
                                  ? probe_wall_layer_pressure(
                                        s, sensor_face(p.wall, length_, top_, p.y, p.diameter), l0_)
                                  : probe_wall_pressure(
                                        s, sensor_face(p.wall, length_, top_, p.y, p.diameter), l0_,
                                        re_, rho0_g_));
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
                out.push_back(probe_depth(s, xg, p.width, length_, l0_, p.method));
                break;
            }
            case ProbeKind::SurfaceProfile:
            case ProbeKind::VelocityProfile:
                break;
        }
    }
    for (const BodyInfo& b : loaded_) {
        const BodyLoad l = body_load(s, faces_, patch_of_id_, b.id, b.about, rho0_g_);
        out.push_back(l.fx);
        out.push_back(l.fy);
        out.push_back(l.mz);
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
