// SPDX-License-Identifier: MIT
#include "kernels/collision.hpp"

#include <cmath>

namespace wcmps::kernels {

long long collision(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                    const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                    const std::int32_t* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT wall_nx,
                    const Real* WCMPS_RESTRICT wall_ny, const CellListView& cells, Real distance,
                    Real restitution, Real* WCMPS_RESTRICT du, Real* WCMPS_RESTRICT dv) {
    const Real dc2 = distance * distance;
    const Real reach2 = 4 * dc2;  // wall-layer neighbours within 2 d_c (= l0 by default)
    const Real c_fluid = Real(0.5) * (1 + restitution);
    const Real c_wall = 1 + restitution;
    long long pairs = 0;
#pragma omp parallel for default(none)                                                          \
    shared(n, x, y, u, v, kind, wall_nx, wall_ny, cells, distance, dc2, reach2, c_fluid, c_wall, \
               restitution, du, dv) reduction(+ : pairs) schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kFluid) {
            du[i] = dv[i] = 0;
            continue;
        }
        const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i];
        Real ax = 0, ay = 0, wnx = 0, wny = 0, wvn = 0;
        int count = 0, nwall = 0;
        for (const IndexRange r : cells.stencil(i)) {
#pragma omp simd reduction(+ : ax, ay, count, wnx, wny, wvn, nwall)
            for (Index j = r.begin; j < r.end; ++j) {
                const Real dx = x[j] - xi, dy = y[j] - yi;
                const Real r2 = dx * dx + dy * dy;
                const Real approach = (u[j] - ui) * dx + (v[j] - vi) * dy;  // v_n r_ij
                const bool hit = (r2 > Real(0)) & (r2 < dc2) & (approach < Real(0));
                const Real c = kind[j] == kFluid ? c_fluid : c_wall;
                const Real s = hit ? c * approach / (hit ? r2 : Real(1)) : Real(0);
                ax += s * dx;
                ay += s * dy;
                count += hit ? 1 : 0;
                // Wall-face test: signed distance of i beyond the wall-layer line of j.
                const Real sn = -(dx * wall_nx[j] + dy * wall_ny[j]);
                const bool face = (kind[j] == kWall) & (r2 < reach2) & (sn > -distance);
                wnx += face ? wall_nx[j] : Real(0);
                wny += face ? wall_ny[j] : Real(0);
                wvn += face ? u[j] * wall_nx[j] + v[j] * wall_ny[j] : Real(0);
                nwall += face ? 1 : 0;
            }
        }
        if (nwall > 0) {
            const Real len = std::sqrt(wnx * wnx + wny * wny);
            if (len > 0) {
                const Real nx = wnx / len, ny = wny / len;
                // Normal velocity of i relative to the wall (mean of the wall particles').
                const Real vn = (ui + ax) * nx + (vi + ay) * ny - wvn / nwall;
                if (vn > 0) {
                    ax -= (1 + restitution) * vn * nx;
                    ay -= (1 + restitution) * vn * ny;
                    ++count;
                }
            }
        }
        du[i] = ax;
        dv[i] = ay;
        pairs += count;
    }
    return pairs;
}

}  // namespace wcmps::kernels
