// SPDX-License-Identifier: MIT
/// \file
/// \brief The particle kinds as Real numbers, for the neighbour kernels that read the kind of
/// each candidate.
///
/// Why: a kernel that loads an int32 kind in its block loop and converts it to a double mask is
/// vectorised by GCC 12 with 32-byte vectors, half the 8-lane block (bench/README.md: the full
/// collision pass took 24.0-25.3 ms at 10^5 particles that way, 14.6-15.2 ms with Real kinds).
/// The engine keeps the Real copy in RealField::KindR and refreshes it at every sort.
#pragma once

#include "engine/core/types.hpp"

#include <cstdint>

namespace wcmps::kernels {

/// kind_real[i] = kind[i] as a Real (0 fluid, 1 wall layer, 2 dummy).
inline void kinds_as_real(Index n, const std::int32_t* kind, Real* kind_real) {
#pragma omp parallel for default(none) firstprivate(n, kind, kind_real) schedule(static)
    for (Index i = 0; i < n; ++i)
        kind_real[i] = static_cast<Real>(kind[i]);
}

}  // namespace wcmps::kernels
