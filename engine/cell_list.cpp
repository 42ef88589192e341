// SPDX-License-Identifier: MIT
#include "engine/cell_list.hpp"

#include "engine/core/morton.hpp"
#include "engine/particle_store.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace wcmps {

CellGrid::CellGrid(Real x0, Real y0, Real x1, Real y1, Real cell_size, CellOrder order)
    : x0_(x0), y0_(y0), h_(cell_size), inv_h_(1 / cell_size), order_(order) {
    if (!(cell_size > 0) || !(x1 > x0) || !(y1 > y0))
        throw std::invalid_argument("CellGrid: empty domain or non-positive cell size");
    const Real fx = std::ceil((x1 - x0) / cell_size);
    const Real fy = std::ceil((y1 - y0) / cell_size);
    if (fx * fy > 2.0e8) throw std::invalid_argument("CellGrid: more than 2e8 cells");
    nx_ = std::max<Index>(1, static_cast<Index>(fx));
    ny_ = std::max<Index>(1, static_cast<Index>(fy));
    const auto nc = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);

    // Rank cells by their Morton code (or row-major index).
    std::vector<std::uint64_t> key(nc);
    for (Index cy = 0; cy < ny_; ++cy)
        for (Index cx = 0; cx < nx_; ++cx)
            key[static_cast<std::size_t>(cy * nx_ + cx)] =
                order == CellOrder::Morton
                    ? morton::encode(static_cast<std::uint32_t>(cx), static_cast<std::uint32_t>(cy))
                    : static_cast<std::uint64_t>(cy * nx_ + cx);
    std::vector<Index> by_key(nc);
    std::iota(by_key.begin(), by_key.end(), 0);
    std::sort(by_key.begin(), by_key.end(), [&](Index a, Index b) {
        return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
    });
    rank_.assign(nc, 0);
    for (std::size_t r = 0; r < nc; ++r)
        rank_[static_cast<std::size_t>(by_key[r])] = static_cast<Index>(r);

    stencil_.assign(nc * kMaxRangesPerCell, 0);
    stencil_count_.assign(nc, 0);
    for (Index cy = 0; cy < ny_; ++cy) {
        for (Index cx = 0; cx < nx_; ++cx) {
            const Index r = rank_[static_cast<std::size_t>(cy * nx_ + cx)];
            Index* s = stencil_.data() + static_cast<std::ptrdiff_t>(r) * kMaxRangesPerCell;
            int k = 0;
            for (Index dy = -1; dy <= 1; ++dy)
                for (Index dx = -1; dx <= 1; ++dx) {
                    const Index ux = cx + dx, uy = cy + dy;
                    if (ux < 0 || uy < 0 || ux >= nx_ || uy >= ny_) continue;
                    s[k++] = rank_[static_cast<std::size_t>(uy * nx_ + ux)];
                }
            std::sort(s, s + k);
            stencil_count_[static_cast<std::size_t>(r)] = static_cast<std::uint8_t>(k);
        }
    }
}

BinResult CellList::sort_and_build(const CellGrid& grid, ParticleStore& store, const Real* x,
                                   const Real* y, bool all_fields) {
    const Index n = store.size();
    const Index nc = grid.num_cells();
    BinResult result;
    rank_.resize(static_cast<std::size_t>(n));
    Index n_out = 0;
#pragma omp parallel for default(none) shared(grid, x, y, n) reduction(+ : n_out) schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Index r = grid.rank_of(x[i], y[i]);
        rank_[static_cast<std::size_t>(i)] = r;
        n_out += (r < 0);
    }
    if (n_out > 0) {
        for (Index i = 0; i < n; ++i)
            if (rank_[static_cast<std::size_t>(i)] < 0) result.outside.push_back(i);
        return result;
    }

    // Stable parallel counting sort by cell rank: thread t owns the chunk [b_t, e_t) of the
    // current order and writes its particles after those of threads < t in every cell.
    const int nt = omp_get_max_threads();
    hist_.assign(static_cast<std::size_t>(nt) * static_cast<std::size_t>(nc), 0);
    perm_.resize(static_cast<std::size_t>(n));
    cell_begin_.assign(static_cast<std::size_t>(nc) + 1, 0);
#pragma omp parallel default(none) shared(n, nc, nt) num_threads(nt)
    {
        const int t = omp_get_thread_num();
        const int tn = omp_get_num_threads();
        // Chunks are defined by tn, the actual team size: the result does not depend on it.
        const Index b = static_cast<Index>(static_cast<long long>(n) * t / tn);
        const Index e = static_cast<Index>(static_cast<long long>(n) * (t + 1) / tn);
        Index* h = hist_.data() + static_cast<std::ptrdiff_t>(t) * nc;
        for (Index i = b; i < e; ++i)
            ++h[rank_[static_cast<std::size_t>(i)]];
#pragma omp barrier
#pragma omp single
        {
            Index offset = 0;
            for (Index c = 0; c < nc; ++c) {
                cell_begin_[static_cast<std::size_t>(c)] = offset;
                for (int s = 0; s < tn; ++s) {
                    Index& hs = hist_[static_cast<std::size_t>(s) * static_cast<std::size_t>(nc) +
                                      static_cast<std::size_t>(c)];
                    const Index cnt = hs;
                    hs = offset;
                    offset += cnt;
                }
            }
            cell_begin_[static_cast<std::size_t>(nc)] = offset;
        }
        for (Index i = b; i < e; ++i)
            perm_[static_cast<std::size_t>(h[rank_[static_cast<std::size_t>(i)]]++)] = i;
    }
    store.reorder(perm_, all_fields);
    build_ranges(grid, n);
    build_shares(store.data(IntField::Kind), n);
    return result;
}

void CellList::build_shares(const std::int32_t* kind, Index n) {
    // Cost of a target relative to a fluid one: the viscous and gradient passes skip wall and
    // dummy targets, the density moments give them the plain number density (about half a
    // fluid target's sums); 0.25 balances the three together. An even split of the sorted
    // order gives a dam break's threads unequal work: the water starts at one end of the tank.
    // In quarters, per whole block of kRangeAlignment (shares start on block boundaries, as the
    // candidate ranges do): integer sums, exact, so the split is the one-at-a-time sum's.
    const int nt = std::max(1, omp_get_max_threads());
    share_begin_.assign(static_cast<std::size_t>(nt) + 1, n);
    share_begin_[0] = 0;
    if (nt == 1) return;
    const Index nb = (n + kRangeAlignment - 1) / kRangeAlignment;
    block_cost_.resize(static_cast<std::size_t>(nb));
    long long total4 = 0;
#pragma omp parallel for default(none) shared(kind, n, nb) reduction(+ : total4) schedule(static)
    for (Index b = 0; b < nb; ++b) {
        int c = 0;
        for (Index i = b * kRangeAlignment; i < std::min(n, (b + 1) * kRangeAlignment); ++i)
            c += kind[i] == kFluid ? 4 : 1;
        block_cost_[static_cast<std::size_t>(b)] = c;
        total4 += c;
    }
    const double total = 0.25 * static_cast<double>(total4);
    long long acc4 = 0;
    int t = 1;
    for (Index b = 0; b < nb && t < nt; ++b) {
        while (t < nt && 0.25 * static_cast<double>(acc4) >= total * t / nt)
            share_begin_[static_cast<std::size_t>(t++)] = b * kRangeAlignment;
        acc4 += block_cost_[static_cast<std::size_t>(b)];
    }
}

bool CellList::build_sorted(const CellGrid& grid, const Real* x, const Real* y, Index n) {
    const Index nc = grid.num_cells();
    cell_begin_.assign(static_cast<std::size_t>(nc) + 1, 0);
    Index prev = 0;
    for (Index i = 0; i < n; ++i) {
        const Index r = grid.rank_of(x[i], y[i]);
        if (r < prev) return false;  // outside (-1) or not sorted
        ++cell_begin_[static_cast<std::size_t>(r) + 1];
        prev = r;
    }
    for (Index c = 0; c < nc; ++c)
        cell_begin_[static_cast<std::size_t>(c) + 1] += cell_begin_[static_cast<std::size_t>(c)];
    perm_.resize(static_cast<std::size_t>(n));
    std::iota(perm_.begin(), perm_.end(), 0);
    build_ranges(grid, n);
    share_begin_.clear();  // no kinds here: kernels split evenly
    return true;
}

void CellList::build_ranges(const CellGrid& grid, Index n) {
    const Index nc = grid.num_cells();
    cell_of_.resize(static_cast<std::size_t>(n));
    nranges_.resize(static_cast<std::size_t>(nc));
    ranges_.resize(static_cast<std::size_t>(nc) * kMaxRangesPerCell);
    const Index* begin = cell_begin_.data();
#pragma omp parallel for default(none) shared(grid, nc, begin, n) schedule(dynamic, 1024)
    for (Index c = 0; c < nc; ++c) {
        // An empty cell's stencil is left empty: stencils are asked for through a particle
        // (CellListView::stencil), and most cells of a dam-break grid hold air.
        if (begin[c] == begin[c + 1]) {
            nranges_[static_cast<std::size_t>(c)] = 0;
            continue;
        }
        for (Index i = begin[c]; i < begin[c + 1]; ++i)
            cell_of_[static_cast<std::size_t>(i)] = c;
        IndexRange* out = ranges_.data() + static_cast<std::ptrdiff_t>(c) * kMaxRangesPerCell;
        int k = 0;
        for (const Index s : grid.stencil_ranks(c)) {
            Index b = begin[s], e = begin[s + 1];
            if (b == e) continue;
            // Round outwards to whole blocks; ranges that then touch or overlap are merged.
            b -= b % kRangeAlignment;
            e = std::min(n, (e + kRangeAlignment - 1) / kRangeAlignment * kRangeAlignment);
            if (k > 0 && out[k - 1].end >= b) {
                out[k - 1].end = std::max(out[k - 1].end, e);
            } else {
                out[k++] = {b, e};
            }
        }
        nranges_[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(k);
    }
}

}  // namespace wcmps
