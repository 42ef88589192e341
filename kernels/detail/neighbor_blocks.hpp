// SPDX-License-Identifier: MIT
/// \file
/// \brief The one neighbour-loop skeleton of every kernel: the candidates of particle i are
/// visited in blocks of kLanes consecutive particles (the cell list aligns its ranges to them),
/// with one accumulator per lane, so that the block body compiles to whole AVX-512 (or AVX2)
/// vectors with no remainder loop and no horizontal reduction per range. Leftovers at the end
/// of the arrays take the same body on lane 0.
#pragma once

#include "engine/core/cell_list_view.hpp"
#include "engine/core/types.hpp"
#include "kernels/detail/simd16.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace wcmps::kernels::detail {

inline constexpr int kLanes = static_cast<int>(kRangeAlignment);
// The AVX-512 paths of the culled loop and of its block boxes (neighbor_blocks.cpp) hold one
// block of 8 doubles, or 8 boxes, per 512-bit vector: another block size or precision needs
// them rewritten (with 16 lanes they silently skipped half the boxes).
static_assert(kLanes == 8 && sizeof(Real) == 8, "the AVX-512 block paths assume 8 doubles");

/// The targets of the calling thread in a parallel region over [0, n): the cell list's
/// cost-balanced share (CellListView::share_begin) when it was made for this team size, else
/// the even split of schedule(static). Either way each target is computed by one thread from
/// the same inputs, so results do not depend on the split.
inline IndexRange thread_share(const CellListView& cells, Index n) {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    if (cells.share_begin != nullptr && cells.shares == nt && cells.share_begin[nt] == n)
        return {cells.share_begin[t], cells.share_begin[t + 1]};
    return {static_cast<Index>(static_cast<long long>(n) * t / nt),
            static_cast<Index>(static_cast<long long>(n) * (t + 1) / nt)};
}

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

/// Bounding boxes of the blocks [kLanes b, kLanes b + kLanes) of consecutive particles [m],
/// for for_each_candidate_culled.
struct BlockBoxes {
    std::vector<Real> x0, x1, y0, y1;
    void build(const Real* x, const Real* y, Index n);
};

/// The whole blocks of one cell's stencil with their boxes packed contiguously, and the
/// leftovers at the array end: shared by the targets of that cell (they are consecutive in
/// the sorted order), one per thread.
struct alignas(64) StencilBlocks {
    Index cell = -1;
    int nblocks = 0;
    std::vector<Index> block;            ///< first particle of each whole block, ascending
    std::vector<Real> x0, x1, y0, y1;    ///< their boxes
    std::vector<Index> kept;             ///< scratch: the kept blocks of one target
    Index tail_begin = 0, tail_end = 0;  ///< leftover candidates (end of the arrays)
    void load(const CellListView& cells, const BlockBoxes& bb, Index c);
};

/// The scratch of one culled neighbour pass, made by the kernel for that call (kernels keep
/// nothing between calls): the block boxes of the very positions the pass is given (an O(n)
/// pass, under 1 % of a neighbour pass: 35 us at 10^5 particles on 1 thread), so they can never
/// be stale, and one StencilBlocks per OpenMP thread.
class CulledPass {
  public:
    CulledPass(const Real* x, const Real* y, Index n);
    const BlockBoxes& boxes() const { return boxes_; }
    /// The StencilBlocks of the calling thread (omp_get_thread_num(); 0 outside a parallel
    /// region).
    StencilBlocks& blocks_of_this_thread();

  private:
    BlockBoxes boxes_;
    std::vector<StencilBlocks> blocks_;
};

/// The whole blocks of particle i's stencil whose bounding box comes within sqrt(reach2) of
/// (xi, yi), into sb.kept (ascending; sb the calling thread's StencilBlocks); returns their
/// count. The leftovers at the end of the arrays are sb.tail_begin .. tail_end.
inline __attribute__((always_inline)) int kept_blocks(const CellListView& cells, CulledPass& pass,
                                                      StencilBlocks& sb, Index i, Real xi, Real yi,
                                                      Real reach2) {
    const Index c = cells.cell_of[i];
    if (c != sb.cell) sb.load(cells, pass.boxes(), c);
    const Real* WCMPS_RESTRICT bx0 = sb.x0.data();
    const Real* WCMPS_RESTRICT bx1 = sb.x1.data();
    const Real* WCMPS_RESTRICT by0 = sb.y0.data();
    const Real* WCMPS_RESTRICT by1 = sb.y1.data();
    const Index* WCMPS_RESTRICT blk = sb.block.data();
    Index* WCMPS_RESTRICT lst = sb.kept.data();
    const int nb = sb.nblocks;
    int cnt = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    // Eight boxes at once; the indices of the kept blocks are packed to the front of lst + cnt
    // (a register compress: the memory form is slow on AMD Zen 4).
    const __m512d vx = _mm512_set1_pd(xi), vy = _mm512_set1_pd(yi), vr = _mm512_set1_pd(reach2);
    const __m512d zero = _mm512_setzero_pd();
    const __mmask8 all = 0xFF;  // maskz forms: GCC 12's unmasked max warns (maybe-uninitialized)
    for (int b = 0; b < nb; b += kLanes) {
        const int m = std::min(kLanes, nb - b);
        const auto lm = static_cast<__mmask8>((1u << m) - 1u);
        const __m512d ex =
            _mm512_maskz_max_pd(all, _mm512_sub_pd(_mm512_maskz_loadu_pd(lm, bx0 + b), vx),
                                _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(lm, bx1 + b)));
        const __m512d ey =
            _mm512_maskz_max_pd(all, _mm512_sub_pd(_mm512_maskz_loadu_pd(lm, by0 + b), vy),
                                _mm512_sub_pd(vy, _mm512_maskz_loadu_pd(lm, by1 + b)));
        // max(0, e), in this order: vmaxpd returns its second operand if either is NaN (a
        // NaN target or box), which the unordered compare below then keeps.
        const __m512d dx = _mm512_maskz_max_pd(all, zero, ex);
        const __m512d dy = _mm512_maskz_max_pd(all, zero, ey);
        const __m512d d2 = _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx));
        const __mmask8 k = _mm512_mask_cmp_pd_mask(lm, d2, vr, _CMP_NGE_UQ);
        const __m256i idx = _mm256_maskz_loadu_epi32(lm, blk + b);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(lst + cnt),
                            _mm256_maskz_compress_epi32(k, idx));
        cnt += __builtin_popcount(static_cast<unsigned>(k));
    }
#else
    for (int b = 0; b < nb; ++b) {
        const Real ex = std::max(bx0[b] - xi, xi - bx1[b]);
        const Real ey = std::max(by0[b] - yi, yi - by1[b]);
        const Real dx = ex < 0 ? Real(0) : ex, dy = ey < 0 ? Real(0) : ey;  // NaN kept
        lst[cnt] = blk[b];
        cnt += !(dx * dx + dy * dy >= reach2) ? 1 : 0;
    }
#endif
    return cnt;
}

/// As for_each_candidate, but the body runs only for the blocks whose bounding box comes
/// within sqrt(reach2) of (xi, yi): a block beyond cannot hold a neighbour within the reach.
///
/// Why: a 3 x 3 stencil of cells of 4.2 l0 holds about 186 candidates (23 blocks) per
/// particle, of which 47 lie within re = 4 l0; 49 % of the blocks have no lane within re and
/// their boxes put 39 % of them beyond (bench fixture, 10^5 particles). The test takes one
/// vector pass per 8 blocks of the cell's packed stencil (4 loads, a distance, a compare and
/// a compress of the block indices). That pays for a body of 20-40 vector operations
/// (viscous, SPS, gradients, moments), not for the number density's 12: its plain loop stays
/// faster (bench/README.md).
///
/// Results are bit-identical to for_each_candidate for bodies that add exactly 0 beyond the
/// reach (every kernel's weight is 0 there): a skipped block added +0 or -0 to each lane,
/// which leaves a sum unchanged, and the kept blocks keep their order. A NaN target keeps
/// every block (the unordered compare), so its sums stay NaN.
template <class Body>
inline __attribute__((always_inline)) void for_each_candidate_culled(const CellListView& cells,
                                                                     CulledPass& pass, Index i,
                                                                     Real xi, Real yi, Real reach2,
                                                                     Body&& body) {
    StencilBlocks& sb = pass.blocks_of_this_thread();
    const int cnt = kept_blocks(cells, pass, sb, i, xi, yi, reach2);
    const Index* WCMPS_RESTRICT lst = sb.kept.data();
    for (int q = 0; q < cnt; ++q) {
        const Index j0 = lst[q];
#pragma omp simd
        for (int l = 0; l < kLanes; ++l)
            body(j0 + l, l);
    }
    // Leftovers at the end of the arrays, after every block as in for_each_candidate (they
    // can only end the last range).
    for (Index j = sb.tail_begin; j < sb.tail_end; ++j)
        body(j, 0);
}

/// The single-precision form of for_each_candidate_culled: the kept blocks two at a time in
/// one vector of 16 lanes (simd16.hpp). body(load, lanes) gets a loader, load(a) = the 16
/// candidates' values of the float array a, and the mask of the lanes that hold a candidate:
/// the body must weigh the others 0 (a lone last block fills lanes 0-7, a leftover candidate
/// lane 0; the empty lanes read 0, a position that may lie within the reach). The number
/// density takes it too: in 16 lanes the block test costs less than the blocks it skips.
template <class Body>
inline __attribute__((always_inline)) void for_each_block_pair_culled(const CellListView& cells,
                                                                      CulledPass& pass, Index i,
                                                                      Real xi, Real yi, Real reach2,
                                                                      Body&& body) {
    StencilBlocks& sb = pass.blocks_of_this_thread();
    const int cnt = kept_blocks(cells, pass, sb, i, xi, yi, reach2);
    const Index* WCMPS_RESTRICT lst = sb.kept.data();
    int q = 0;
    for (; q + 2 <= cnt; q += 2) {
        const Index j0 = lst[q], j1 = lst[q + 1];
        body(
            [ j0, j1 ](const float* a)
                __attribute__((always_inline)) { return simd::load_pair(a, j0, j1); },
            simd::kAllLanes);
    }
    if (q < cnt) {
        const Index j0 = lst[q];
        body(
            [j0](const float* a) __attribute__((always_inline)) { return simd::load_low(a, j0); },
            simd::kLowLanes);
    }
    for (Index j = sb.tail_begin; j < sb.tail_end; ++j)
        body(
            [j](const float* a) __attribute__((always_inline)) { return simd::set1(a[j]); },
            simd::kLane0);
}

/// Float copies of a single-precision pass's inputs, made by the kernel for that call.
/// Positions are stored relative to the centre of their bounding box: the largest coordinate
/// is then half the extent, and its rounding 2^-25 of the extent (0.1 um in the 3.2 m Zhou
/// tank, 1e-5 of l0 = 0.01 m). Every difference r_j - r_i is formed from these, so no pair
/// converts anything.
///
/// The memory (not the values: every element is written before it is read) comes from a pool
/// of the calling thread that outlives the call: fresh buffers would cost their page faults and
/// zeroing on every pass, a large share of a float pass.
class FloatCopies {
  public:
    /// What a copy subtracts before rounding, so that the differences of neighbours keep their
    /// digits: nothing, the largest value (the continuity PND, about n0), or the centre of the
    /// values' range (velocities: a uniform stream then drops out, and a dam-break front of
    /// 0-5 m/s rounds as 2.5 m/s).
    enum class Shift { None, Max, Centre };
    /// One more field to copy: a[n], or nothing (a null).
    struct Source {
        const Real* a = nullptr;
        Shift shift = Shift::None;
    };
    static constexpr int kMaxFields = 8;
    /// x, y relative to the centre of their bounding box, and the fields `more` (at most
    /// kMaxFields), in one parallel region: a pass over a few thousand particles pays for each
    /// region it opens (with one region per copy the small Martin & Moyce case ran slower in
    /// single than in double).
    FloatCopies(const Real* x, const Real* y, Index n, std::initializer_list<Source> more = {});
    ~FloatCopies();
    FloatCopies(const FloatCopies&) = delete;
    FloatCopies& operator=(const FloatCopies&) = delete;
    const float* x() const { return x_; }
    const float* y() const { return y_; }
    /// The copy of more[k] (null where its source was null).
    const float* field(int k) const { return fields_[k]; }

  private:
    float* take();
    Index n_;
    std::size_t first_;  ///< the pool's buffers from here on are this object's
    float* x_ = nullptr;
    float* y_ = nullptr;
    float* fields_[kMaxFields] = {};
};

}  // namespace wcmps::kernels::detail
