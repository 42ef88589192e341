// SPDX-License-Identifier: MIT
#include "engine/analysis/body_sensor.hpp"

#include "engine/analysis/probes.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace wcmps {

Real probe_body_pressure(const ParticleStore& s, const ProbeConfig& p, Real l0, Real re,
                         Real rho0_g) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* pr = s.data(RealField::P);
    const std::int32_t* kind = s.data(IntField::Kind);
    const std::int32_t* body = s.data(IntField::Body);
    const Real cx = p.face_point[0], cy = p.face_point[1];
    const Real tx = p.face_tangent[0], ty = p.face_tangent[1];
    const Real nx = p.face_normal[0], ny = p.face_normal[1];
    const Real h = Real(0.5) * p.diameter;
    if (p.source == PressureSource::Wall) {
        std::vector<std::pair<Real, Real>> col;  // (s along the face, pressure at the face)
        for (Index i = 0; i < s.size(); ++i) {
            if (kind[i] != kWall || body[i] != p.body) continue;
            const Real dx = x[i] - cx, dy = y[i] - cy;
            const Real along = dx * tx + dy * ty, behind = dx * nx + dy * ny;
            if (std::abs(along) > h + 2 * l0 || behind < -0.25 * l0 || behind > 1.5 * l0) continue;
            const Real yf = cy + along * ty;
            col.emplace_back(along,
                             pr[i] > 0 ? std::max(Real(0), pr[i] + rho0_g * (y[i] - yf)) : Real(0));
        }
        return interpolant_mean(col, -h, h);
    }
    const int n =
        std::max(1, static_cast<int>(std::ceil(2 * h * kSensorPointsPerL0 / l0 - Real(1e-9))));
    const Real re2 = re * re, inv_re = 1 / re;
    Real sum = 0;
    for (int k = 0; k < n; ++k) {
        const Real t = -h + (k + Real(0.5)) * (2 * h) / n;
        const Real px = cx + t * tx, py = cy + t * ty;
        Real num = 0, den = 0, least = 0;
        for (Index i = 0; i < s.size(); ++i) {
            if (kind[i] != kFluid) continue;
            const Real dx = x[i] - px, dy = y[i] - py, r2 = dx * dx + dy * dy;
            if (r2 >= re2) continue;
            const Real w = std::pow(1 - std::sqrt(r2) * inv_re, 3);
            num += w * (pr[i] + rho0_g * dy);
            den += w;
            least = std::min(least, pr[i]);
        }
        if (den > 0) sum += std::max(num / den, least);
    }
    return sum / n;
}

}  // namespace wcmps
