// SPDX-License-Identifier: MIT
/// \file
/// \brief Background cell grid, Morton (or row-major) cell ranks, and the cell-linked list over
/// particles sorted by cell rank.
///
/// After `sort_by_cell` the particles of each cell occupy one contiguous index range, so the
/// 3 x 3 stencil of a cell is at most 9 contiguous ranges (fewer once ranges that touch in
/// memory are merged). Kernels see only `CellListView`.
#pragma once

#include "engine/core/aligned.hpp"
#include "engine/core/cell_list_view.hpp"
#include "engine/core/types.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace wcmps {

class ParticleStore;

enum class CellOrder {
    Morton,    ///< cells ranked along the Z-order curve of (cx, cy)
    RowMajor,  ///< cells ranked cy * nx + cx
};

/// Geometry of the background grid: covers [x0, x0 + nx h) x [y0, y0 + ny h).
class CellGrid {
  public:
    CellGrid() = default;
    /// `cell_size` must be at least the largest interaction radius (plus a skin).
    CellGrid(Real x0, Real y0, Real x1, Real y1, Real cell_size, CellOrder order);

    Real x0() const { return x0_; }
    Real y0() const { return y0_; }
    Real cell_size() const { return h_; }
    Index nx() const { return nx_; }
    Index ny() const { return ny_; }
    Index num_cells() const { return nx_ * ny_; }
    CellOrder order() const { return order_; }

    /// Rank of the cell containing (x, y), or -1 outside the grid (or for NaN). Points above
    /// the grid belong to its top row: the sky of an open tank is unbounded, and since pairs
    /// within one cell size of each other still share a row or neighbouring rows, the 3 x 3
    /// stencil still finds every neighbour (far pairs in the top row fail the distance test).
    Index rank_of(Real x, Real y) const {
        const Real fx = (x - x0_) * inv_h_;
        Real fy = (y - y0_) * inv_h_;
        // The negated comparisons also reject NaN.
        if (!(fx >= 0 && fy >= 0 && fx < Real(nx_))) return -1;
        fy = fy < Real(ny_) ? fy : Real(ny_) - Real(0.5);
        const auto cx = static_cast<Index>(fx);
        const auto cy = static_cast<Index>(fy);
        return rank_[static_cast<std::size_t>(cy * nx_ + cx)];
    }
    /// Ranks of the (up to 9) cells of the 3 x 3 stencil around cell `rank`, ascending.
    std::span<const Index> stencil_ranks(Index rank) const {
        return {stencil_.data() + static_cast<std::ptrdiff_t>(rank) * kMaxRangesPerCell,
                static_cast<std::size_t>(stencil_count_[static_cast<std::size_t>(rank)])};
    }

  private:
    Real x0_ = 0, y0_ = 0, h_ = 1, inv_h_ = 1;
    Index nx_ = 0, ny_ = 0;
    CellOrder order_ = CellOrder::Morton;
    std::vector<Index> rank_;     // (cy * nx + cx) -> rank
    std::vector<Index> stencil_;  // rank -> sorted stencil ranks, stride 9
    std::vector<std::uint8_t> stencil_count_;
};

/// Result of binning: particles that lie outside the grid cannot be sorted.
struct BinResult {
    std::vector<Index> outside;  ///< indices (before sorting) of particles outside the grid
};

/// The cell-linked list over particles sorted by cell rank.
class CellList {
  public:
    /// Compute the cell rank of every particle from (x, y), stable-sort all particles by it
    /// (counting sort: the order inside a cell is the previous order, so the result is unique
    /// and independent of the thread count), permute every persistent field of `store` (every
    /// field if `all_fields`), and build the cell ranges. If some particles lie outside the grid
    /// nothing is changed and their indices are returned.
    BinResult sort_and_build(const CellGrid& grid, ParticleStore& store, const Real* x,
                             const Real* y, bool all_fields = false);

    /// Build the ranges without moving particles; the particles must already be sorted by cell
    /// rank (e.g. a lattice created in cell order). Returns false if they are not.
    bool build_sorted(const CellGrid& grid, const Real* x, const Real* y, Index n);

    CellListView view() const {
        const int shares = share_begin_.empty() ? 0 : static_cast<int>(share_begin_.size()) - 1;
        return {cell_of_.data(), nranges_.data(), ranges_.data(),
                shares > 0 ? share_begin_.data() : nullptr, shares};
    }
    const AlignedVector<Index>& cell_begin() const { return cell_begin_; }
    std::span<const Index> permutation() const { return perm_; }

  private:
    void build_ranges(const CellGrid& grid, Index n);
    void build_shares(const std::int32_t* kind, Index n);

    AlignedVector<Index> rank_;        // per particle (before sort)
    AlignedVector<Index> perm_;        // gather permutation of the last sort
    AlignedVector<Index> cell_begin_;  // CSR over ranks, size num_cells + 1
    AlignedVector<Index> cell_of_;     // per sorted particle
    AlignedVector<std::uint8_t> nranges_;
    AlignedVector<IndexRange> ranges_;
    std::vector<Index> hist_;         // per thread x per cell
    std::vector<Index> share_begin_;  // CellListView::share_begin: threads + 1 entries, or none
    std::vector<int> block_cost_;     // build_shares: cost of each block of kRangeAlignment
};

}  // namespace wcmps
