// SPDX-License-Identifier: MIT
/// \file
/// \brief Option enums that the case configuration names and the kernels act on (core: both
/// layers use them, neither owns them).
#pragma once

namespace wcmps::kernels {

/// Pair term of the pressure gradient, method.md §1.4:
///   <grad p>_i = (d/n0) sum_j  P_ij (r_j - r_i) / r_ij^2  w_ij             [Pa/m]
enum class GradientForm {
    Plain,        ///< P_ij = p_j - p_i            (Koshizuka; neither repulsive nor conservative)
    MinI,         ///< P_ij = p_j - p-hat_i        (Koshizuka 1998; always repulsive)
    Symmetric,    ///< P_ij = p_i + p_j            (momentum-conserving)
    Cmps,         ///< P_ij = p_i + p_j - p-hat_i - p-hat_j (Khayyer & Gotoh 2008 CMPS)
    CmpsI,        ///< P_ij = p_i + p_j - 2 p-hat_i (PolyMPS type 2; exact for linear fields)
    PndWeighted,  ///< P_ij = n_i p_j / n_j + n_j p_i / n_i
};

/// Arithmetic of the heavy neighbour passes (key solver.precision, method.md §1.9): Double, or
/// Single (float pair arithmetic over 16 lanes, float copies of the inputs with positions
/// relative to the centre of their bounding box; sums reduced to double per target).
enum class Precision { Double, Single };

}  // namespace wcmps::kernels
