// SPDX-License-Identifier: MIT
/// \file
/// \brief The pair term of the PND diffusion sum (method.md §4.1-4.2), written once for the
/// fluid's sum (velocity_derivatives) and the walls' (wall_pnd_rate_and_diffusion): the two
/// must stay antisymmetric in i and j, which is what makes the fluid-wall exchange conserve n.
#pragma once

#include "engine/core/types.hpp"

namespace wcmps::kernels::detail {

/// nc_j - nc_i corrected for the smooth part of the field, for neighbour j at
/// (dx, dy) = r_j - r_i [m]:
///   hydrostatic (kCorrected = false):  nc_j - nc_i + hydro_coef dy
///   gradient    (kCorrected = true):   nc_j - nc_i - (L_i + L_j).(r_j - r_i) / 2
/// with L = (lgx, lgy) the renormalised gradient of nc (Antuono et al. 2010); lgx, lgy are not
/// read in the hydrostatic form.                                                          [1]
template <bool kCorrected>
inline __attribute__((always_inline)) Real pnd_pair_term(const Real* nc, const Real* lgx,
                                                         const Real* lgy, Index j, Real nci,
                                                         Real lxi, Real lyi, Real dx, Real dy,
                                                         Real hydro_coef) {
    if constexpr (kCorrected)
        return nc[j] - nci - Real(0.5) * ((lxi + lgx[j]) * dx + (lyi + lgy[j]) * dy);
    else
        return nc[j] - nci + hydro_coef * dy;
}

}  // namespace wcmps::kernels::detail
