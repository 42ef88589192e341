// SPDX-License-Identifier: MIT
/// \file
/// \brief Particle number density, method.md §0 and §1.2.
///
///   n_i = sum_{j != i, r_ij < re} w(r_ij)                                 [dimensionless]
///
/// Gather form: each i writes only n_out[i], so the result is independent of the thread count.
/// Every particle (fluid, wall, dummy) is both a target i and a source j.
#pragma once

#include "engine/cell_list.hpp"
#include "engine/types.hpp"

namespace wcmps::kernels {

template <class Weight>
void number_density(Index n, const Real* x, const Real* y, const CellListView& cells,
                    const Weight& w, Real* n_out);

/// Same sum restricted to targets of kind `target_kind` (others get n_out = 0 unless
/// `others` is given, whose value is copied). Used to refresh only the fluid part.
template <class Weight>
void number_density_of_kind(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            std::int32_t target_kind, const CellListView& cells, const Weight& w,
                            Real* n_out);

}  // namespace wcmps::kernels
