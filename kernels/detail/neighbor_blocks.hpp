// SPDX-License-Identifier: MIT
/// \file
/// \brief The one neighbour-loop skeleton of every kernel: the candidates of particle i are
/// visited in blocks of kLanes consecutive particles (the cell list aligns its ranges to them),
/// with one accumulator per lane, so that the block body compiles to whole AVX-512 (or AVX2)
/// vectors with no remainder loop and no horizontal reduction per range. Leftovers at the end
/// of the arrays take the same body on lane 0.
#pragma once

#include "engine/cell_list.hpp"
#include "engine/types.hpp"

namespace wcmps::kernels::detail {

inline constexpr int kLanes = static_cast<int>(kRangeAlignment);

/// Per-lane accumulator.
struct Acc {
    Real v[kLanes] = {};
    Real sum() const {
        Real s = 0;
        for (int l = 0; l < kLanes; ++l)
            s += v[l];  // fixed order: reproducible
        return s;
    }
};

/// body(j, lane) for every candidate j of particle i. The body must be branch-free (selects,
/// not ifs) for the block loop to vectorise.
template <class Body>
inline __attribute__((always_inline)) void for_each_candidate(const CellListView& cells, Index i,
                                                              Body&& body) {
    for (const IndexRange r : cells.stencil(i)) {
        Index j0 = r.begin;
        for (; j0 + kLanes <= r.end; j0 += kLanes) {
#pragma omp simd
            for (int l = 0; l < kLanes; ++l)
                body(j0 + l, l);
        }
        for (Index j = j0; j < r.end; ++j)
            body(j, 0);
    }
}

}  // namespace wcmps::kernels::detail
