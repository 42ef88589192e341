// SPDX-License-Identifier: MIT
#include "kernels/collision.hpp"

#include "kernels/detail/neighbor_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace wcmps::kernels {

namespace {
static_assert(kFluid == 0 && kWall == 1 && kDummy == 2, "collision() reads the kinds as numbers");
/// Below any squared pair distance that counts (r2 = 0 is the particle itself, masked).
constexpr Real kTiny = 1e-300;

/// The sums of the pair loop over the candidates of one fluid particle, one per lane.
struct PairSums {
    detail::Acc sx, sy;  ///< velocity change of i [m/s]
    detail::Acc cnt;     ///< colliding pairs
    detail::Acc near;    ///< measure of the wall-layer neighbours within the wall-face reach
};

/// The sums of the wall-face loop, one per lane.
struct FaceSums {
    detail::Acc wx, wy;  ///< the faces' outward normals
    detail::Acc wv;      ///< the faces' normal velocities [m/s]
    detail::Acc nw;      ///< faces
};

/// Candidate j of the pair loop at lane l (dx, dy = r_j - r_i; du, dv = u_j - u_i; kj its kind
/// as a double): the impulse of a pair closer than d_c that approaches, and j's measure as a
/// wall-layer particle within the wall-face reach. Every operation is unconditional, then
/// selected: no control flow.
inline __attribute__((always_inline)) void add_pair(Real dx, Real dy, Real du, Real dv, Real kj,
                                                    Real dc2, Real reach2, Real c_fluid,
                                                    Real c_wall, int l, PairSums& s) {
    const Real r2 = dx * dx + dy * dy;
    const Real approach = du * dx + dv * dy;  // v_n r_ij
    const bool hit = (r2 > Real(0)) & (r2 < dc2) & (approach < Real(0));
    // The kinds as numbers, not selects (GCC 12 if-converts no more of them in this loop):
    // (1 - kj)(2 - kj)/2 is 1 for fluid, 0 for wall and dummy, and kj (2 - kj) is 1 for a
    // wall-layer particle, 0 for fluid and dummy.
    const Real fluid = Real(0.5) * (Real(1) - kj) * (Real(2) - kj);
    const Real c = c_wall + (c_fluid - c_wall) * fluid;
    const Real hitf = hit ? Real(1) : Real(0);
    const Real q = hitf * c * approach / std::max(r2, kTiny);
    s.sx.v[l] += q * dx;
    s.sy.v[l] += q * dy;
    s.cnt.v[l] += hitf;
    // Wall-layer neighbours within the wall-face reach.
    s.near.v[l] += kj * (Real(2) - kj) * std::max(Real(0), reach2 - r2);
}

/// Candidate j of the wall-face loop at lane l (dx, dy = r_j - r_i; nxj, nyj its wall normal,
/// uj, vj its velocity, kj its kind): counts j's face if i is within reach of it.
inline __attribute__((always_inline)) void add_face(Real dx, Real dy, Real nxj, Real nyj, Real uj,
                                                    Real vj, Real kj, Real reach2, Real distance,
                                                    int l, FaceSums& s) {
    // Wall-face test: signed distance of i beyond the wall-layer line of j.
    const Real r2 = dx * dx + dy * dy;
    const Real sn = -(dx * nxj + dy * nyj);
    const bool face = (kj == Real(kWall)) & (r2 < reach2) & (sn > -distance);
    const Real fm = face ? Real(1) : Real(0);
    s.wx.v[l] += fm * nxj;
    s.wy.v[l] += fm * nyj;
    s.wv.v[l] += fm * (uj * nxj + vj * nyj);
    s.nw.v[l] += fm;
}

/// The wall-face response of fluid particle i (velocity ui, vi) to the faces summed in f: its
/// normal velocity relative to the walls' mean, if it moves into them, reflected with the
/// restitution (into ax, ay, counted in count).
inline __attribute__((always_inline)) void face_response(Real ui, Real vi, const FaceSums& f,
                                                         Real restitution, Real& ax, Real& ay,
                                                         Real& count) {
    const Real wnx = f.wx.sum(), wny = f.wy.sum(), wvn = f.wv.sum(), nwall = f.nw.sum();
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
}
}  // namespace

long long collision(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                    const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                    const Real* WCMPS_RESTRICT kind, const Real* WCMPS_RESTRICT wall_nx,
                    const Real* WCMPS_RESTRICT wall_ny, const CellListView& cells, Real distance,
                    Real restitution, Real* WCMPS_RESTRICT du, Real* WCMPS_RESTRICT dv,
                    const Index* targets, Index n_targets) {
    // The count, not the pointer, says whether a list is given: an empty list's data() may be
    // null, and it must mean "no target", not "every particle".
    const bool listed = n_targets >= 0;
    const Index count_i = listed ? n_targets : n;
    const Real dc2 = distance * distance;
    const Real reach2 = 4 * dc2;  // wall-layer neighbours within 2 d_c (= l0 by default)
    const Real c_fluid = Real(0.5) * (1 + restitution);
    const Real c_wall = 1 + restitution;
    long long pairs = 0;
    // Both loops add nothing beyond reach2 (hit needs r2 < dc2 <= reach2): with many targets
    // the blocks beyond it are culled (for_each_candidate_culled; about 1 block in 8 lies
    // within reach = l0 by default). The boxes cost an O(n) pass (0.35 ns per particle), which
    // a few flagged targets (a real step) would not repay: then the plain loop.
    const bool culled = static_cast<long long>(count_i) * 64 >= static_cast<long long>(n);
    std::optional<detail::CulledPass> pass;
    if (culled) pass.emplace(x, y, n);
    detail::CulledPass* bbp = culled ? &*pass : nullptr;
    // The pair count is summed per thread and added atomically: a reduction clause on the
    // parallel loop keeps GCC 12 from vectorising the inner block loop.
#pragma omp parallel default(none)                                                              \
    firstprivate(count_i, listed, targets, x, y, u, v, kind, wall_nx, wall_ny, cells, distance, \
                 dc2, reach2, c_fluid, c_wall, restitution, du, dv, culled, bbp) shared(pairs)
    {
        long long mine = 0;
#pragma omp for schedule(static)
        for (Index k = 0; k < count_i; ++k) {
            const Index i = listed ? targets[k] : k;
            if (kind[i] != Real(kFluid)) {
                du[i] = dv[i] = 0;
                continue;
            }
            const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i];
            // All accumulators are Real: mixing int and double reductions defeats the vectoriser.
            PairSums ps;
            FaceSums fs;
            auto visit = [&](auto&& body) __attribute__((always_inline)) {
                if (culled)
                    detail::for_each_candidate_culled(cells, *bbp, i, xi, yi, reach2, body);
                else
                    detail::for_each_candidate(cells, i, body);
            };
            // Two block loops, pairs then wall faces: GCC 12 does not if-convert the two in one.
            // The first also sums a measure of the wall-layer particles within the wall-face
            // reach, so that the second runs only next to a wall (it finds no face elsewhere).
            // The kind as a double: int32 and double masks mixed in one block defeat the
            // vectoriser's if-conversion (and an int32 load halves its vector width).
            visit([&](Index j, int l) __attribute__((always_inline)) {
                add_pair(x[j] - xi, y[j] - yi, u[j] - ui, v[j] - vi, kind[j], dc2, reach2, c_fluid,
                         c_wall, l, ps);
            });
            if (ps.near.sum() > 0)
                visit([&](Index j, int l) __attribute__((always_inline)) {
                    add_face(x[j] - xi, y[j] - yi, wall_nx[j], wall_ny[j], u[j], v[j], kind[j],
                             reach2, distance, l, fs);
                });
            Real ax = ps.sx.sum(), ay = ps.sy.sum(), count = ps.cnt.sum();
            face_response(ui, vi, fs, restitution, ax, ay, count);
            du[i] = ax;
            dv[i] = ay;
            mine += static_cast<long long>(count);
        }
#pragma omp atomic
        pairs += mine;
    }
    return pairs;
}

long long dpc(Index n, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
              const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
              const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT kind,
              const CellListView& cells, const DpcParams& prm, Real* WCMPS_RESTRICT du,
              Real* WCMPS_RESTRICT dv) {
    const Real l02 = prm.l0 * prm.l0, half2 = Real(0.25) * l02;
    const Real eta2 = Real(0.01) * l02;
    const Real reach2 = prm.reach * prm.reach;
    const Real inv_re = 1 / prm.re;
    const Real th = 1 - Real(0.5) * prm.l0 * inv_re;
    const Real inv_w_half = 1 / (th * th * th);  // 1 / w(l0/2)
    const Real lam = prm.lambda, pmin = prm.p_min, pcap = prm.lambda * prm.p_max;
    const Real kp = prm.dt / prm.rho0;
    long long pairs = 0;
#pragma omp parallel default(none)                                                            \
    firstprivate(n, x, y, u, v, p, kind, cells, reach2, half2, eta2, inv_re, inv_w_half, lam, \
                 pmin, pcap, kp, du, dv) shared(pairs)
    {
        long long mine = 0;
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            if (kind[i] != kFluid) {
                du[i] = dv[i] = 0;
                continue;
            }
            const Real xi = x[i], yi = y[i], ui = u[i], vi = v[i], pi = p[i];
            detail::Acc sx, sy, cnt;
            detail::for_each_candidate(
                cells, i, [&](Index j, int l) __attribute__((always_inline)) {
                    const Real kj = kind[j];
                    const Real rx = xi - x[j], ry = yi - y[j];  // r_ij = r_i - r_j
                    const Real r2 = rx * rx + ry * ry;
                    const bool in = (r2 > Real(0)) & (r2 < reach2);
                    const Real r = std::sqrt(in ? r2 : reach2);
                    const Real t = Real(1) - r * inv_re;
                    const Real chi = std::sqrt(t * t * t * inv_w_half);
                    const Real k = r2 < half2 ? Real(1) : chi;
                    const Real un = (ui - u[j]) * rx + (vi - v[j]) * ry;  // u_ij . r_ij
                    const bool approach = un < Real(0);
                    const Real fm = kj == Real(kFluid) ? Real(0.5) : Real(1);
                    const Real pb = chi * std::min(std::max(lam * std::abs(pi + p[j]), pmin), pcap);
                    const Real inv = 1 / (r2 + eta2);
                    const Real s = approach ? -k * fm * un * inv : kp * pb * inv;
                    const Real sel = in ? s : Real(0);
                    sx.v[l] += sel * rx;
                    sy.v[l] += sel * ry;
                    cnt.v[l] += (in & approach) ? Real(1) : Real(0);
                });
            du[i] = sx.sum();
            dv[i] = sy.sum();
            mine += static_cast<long long>(cnt.sum());
        }
#pragma omp atomic
        pairs += mine;
    }
    return pairs;
}

}  // namespace wcmps::kernels
