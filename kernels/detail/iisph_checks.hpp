// SPDX-License-Identifier: MIT
/// \file
/// \brief Internals the IISPH kernels (kernels/iisph.cpp) and its Jacobi solve
/// (kernels/linear/iisph_jacobi.cpp) share: the argument checks and the thread-count
/// independent average of the density error. Not part of the kernels' interface.
#pragma once

#include "engine/core/types.hpp"
#include "kernels/iisph.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace wcmps::kernels::iisph::checks {

enum Needs : unsigned { kNeedMass = 1, kNeedDt = 2 };

inline void validate(const CubicSpline2D& w, const Params& prm, unsigned needs) {
    if (!(w.h > 0)) throw std::invalid_argument("iisph: smoothing length h must be > 0");
    // The 3 x 3 stencil holds every particle within one cell size only.
    if (!(prm.cell_size >= w.support))
        throw std::invalid_argument(
            "iisph: cell size " + std::to_string(prm.cell_size) +
            " m is smaller than the kernel support 2h = " + std::to_string(w.support) + " m");
    if (!(prm.rho0 > 0)) throw std::invalid_argument("iisph: rho0 must be > 0");
    if ((needs & kNeedMass) && !(prm.mass > 0))
        throw std::invalid_argument("iisph: fluid particle mass must be > 0");
    if ((needs & kNeedDt) && !(prm.dt > 0))
        throw std::invalid_argument("iisph: time step dt must be > 0");
    if ((needs & kNeedDt) && !(prm.omega > 0 && prm.omega <= 1))
        throw std::invalid_argument("iisph: Jacobi relaxation omega must be in (0, 1]");
}

/// sum_i err[i] over the fluid i with p[i] > 0, divided by their number, in an order that does
/// not depend on the thread count: kChunks fixed ranges, each summed in index order, then the
/// partial sums in chunk order.
inline Real average_over_compressed(Index n, const Real* WCMPS_RESTRICT err,
                                    const Real* WCMPS_RESTRICT p, const Real* WCMPS_RESTRICT kind) {
    constexpr Index kChunks = 64;
    Real part[kChunks];
    Index count[kChunks];
    const Index chunk = (n + kChunks - 1) / kChunks;
#pragma omp parallel for default(none) firstprivate(n, chunk, err, p, kind) shared(part, count) \
    schedule(static)
    for (Index c = 0; c < kChunks; ++c) {
        const Index b = std::min(n, c * chunk), e = std::min(n, b + chunk);
        Real s = 0;
        Index k = 0;
        for (Index i = b; i < e; ++i) {
            const bool on = (kind[i] == kFluid) & (p[i] > Real(0));
            s += on ? err[i] : Real(0);
            k += on ? 1 : 0;
        }
        part[c] = s;
        count[c] = k;
    }
    Real s = 0;
    Index k = 0;
    for (Index c = 0; c < kChunks; ++c) {
        s += part[c];
        k += count[c];
    }
    return k > 0 ? s / static_cast<Real>(k) : Real(0);
}

}  // namespace wcmps::kernels::iisph::checks
