// SPDX-License-Identifier: MIT
/// \file
/// \brief The read-only view of the cell-linked list that neighbour kernels receive: for each
/// particle, the contiguous index ranges of the particles in its cell's 3 x 3 stencil
/// (engine/cell_list.hpp builds it). Part of the core: kernels and engine both use it.
#pragma once

#include "engine/core/types.hpp"

#include <cstddef>
#include <cstdint>
#include <span>

namespace wcmps {

struct IndexRange {
    Index begin;
    Index end;
};

inline constexpr int kMaxRangesPerCell = 9;
/// Stencil ranges start and end on multiples of this (except at the end of the arrays), so
/// that kernels run whole SIMD blocks of 8 doubles. The extra candidates (and those in gaps
/// that rounding merges) lie in cells outside the 3 x 3 stencil, at least one cell size away:
/// the distance test gives them weight 0, and since ranges never overlap nothing counts twice.
inline constexpr Index kRangeAlignment = 8;

/// The read-only view that neighbour kernels receive.
struct CellListView {
    const Index* WCMPS_RESTRICT cell_of = nullptr;         ///< rank of each particle's cell
    const std::uint8_t* WCMPS_RESTRICT nranges = nullptr;  ///< ranges in each cell's stencil
    const IndexRange* WCMPS_RESTRICT ranges = nullptr;     ///< kMaxRangesPerCell per cell
    /// Work shares of the heavy neighbour passes: thread t of a team of `shares` threads takes
    /// the targets [share_begin[t], share_begin[t + 1]), chosen so that each share holds the
    /// same cost (a fluid target costs more than a wall or dummy one, and the fluid is not
    /// spread evenly over the sorted order: a dam break starts with it all at one end). Null
    /// (shares = 0) when the list was built without kinds; kernels then split evenly.
    const Index* WCMPS_RESTRICT share_begin = nullptr;
    int shares = 0;

    /// Contiguous ranges of particles that include every particle within one cell size of
    /// particle i (and some farther ones), aligned to kRangeAlignment, ascending, disjoint.
    std::span<const IndexRange> stencil(Index i) const { return cell_stencil(cell_of[i]); }
    /// The same ranges for every particle of cell rank c.
    std::span<const IndexRange> cell_stencil(Index c) const {
        return {ranges + static_cast<std::ptrdiff_t>(c) * kMaxRangesPerCell,
                static_cast<std::size_t>(nranges[c])};
    }
};

}  // namespace wcmps
