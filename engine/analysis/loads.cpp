// SPDX-License-Identifier: MIT
#include "engine/analysis/loads.hpp"

#include <algorithm>

namespace wcmps {

std::vector<std::int32_t> patches_by_id(const std::vector<FacePatch>& faces) {
    std::int32_t top = -1;
    for (const FacePatch& f : faces)
        top = std::max(top, f.id);
    std::vector<std::int32_t> out(static_cast<std::size_t>(top + 1), -1);
    for (std::size_t k = 0; k < faces.size(); ++k)
        out[static_cast<std::size_t>(faces[k].id)] = static_cast<std::int32_t>(k);
    return out;
}

// The load on a body (method.md §7.4). Its wetted outline is shared between its wall-layer
// particles (each takes the points of the outline nearer to it than to any other), so the sum of
// pressure x share x normal is the midpoint rule of the integral of p n over the outline. The
// particle's pressure is carried to its face point with the hydrostatic gradient, as the
// dummies carry the wall layer's pressure behind it (method.md §1.7): a particle l0/2 under the
// top face of a submerged box reads rho0 g l0/2 more than the face, one above its bottom face as
// much less, and without the correction a box of height h would feel a buoyancy short by l0 / h.
// A particle at p <= 0 (dry, or at the free surface) adds nothing.
BodyLoad body_load(const ParticleStore& s, const std::vector<FacePatch>& faces,
                   const std::vector<std::int32_t>& patch_of_id, std::int32_t body,
                   std::array<Real, 2> about, Real rho0_g, bool (*keep)(Real x, Real y)) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* p = s.data(RealField::P);
    const std::int32_t* id = s.data(IntField::Id);
    const std::int32_t* kind = s.data(IntField::Kind);
    BodyLoad load;
    for (Index i = 0; i < s.size(); ++i) {
        if (kind[i] != kWall) continue;
        const auto k = static_cast<std::size_t>(id[i]);
        if (k >= patch_of_id.size() || patch_of_id[k] < 0) continue;
        const FacePatch& f = faces[static_cast<std::size_t>(patch_of_id[k])];
        if (f.body != body) continue;
        const Real qx = x[i] + f.dx, qy = y[i] + f.dy;
        if (keep && !keep(qx, qy)) continue;
        const Real pf = p[i] > 0 ? std::max(Real(0), p[i] - rho0_g * f.dy) : Real(0);
        const Real fx = pf * f.length * f.nx, fy = pf * f.length * f.ny;
        load.fx += fx;
        load.fy += fy;
        load.mz += (qx - about[0]) * fy - (qy - about[1]) * fx;
    }
    return load;
}

}  // namespace wcmps
