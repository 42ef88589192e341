// SPDX-License-Identifier: MIT
/// \file
/// \brief Basic scalar types, particle kinds and the restrict macro shared by engine and kernels.
#pragma once

#include <cstdint>

#if defined(__GNUC__) || defined(__clang__)
#define WCMPS_RESTRICT __restrict__
#else
#define WCMPS_RESTRICT
#endif

namespace wcmps {

using Real = double;            ///< all physical quantities, SI units
using Index = std::int32_t;     ///< particle and cell indices
inline constexpr int kDim = 2;  ///< space dimension d of the MPS operators (method.md §0)

/// What a particle is. Values are stored in the Kind field (int32).
enum class Kind : std::int32_t {
    Fluid = 0,  ///< moves with the flow
    Wall = 1,   ///< wall layer: pressure from the equation of state, enters the pressure gradient
    Dummy = 2,  ///< dummy (ghost) layers behind the wall: complete the number density near walls
};

inline constexpr std::int32_t kFluid = static_cast<std::int32_t>(Kind::Fluid);
inline constexpr std::int32_t kWall = static_cast<std::int32_t>(Kind::Wall);
inline constexpr std::int32_t kDummy = static_cast<std::int32_t>(Kind::Dummy);

}  // namespace wcmps
