// SPDX-License-Identifier: MIT
#include "kernels/detail/neighbor_blocks.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace wcmps::kernels::detail {

// GCC 12's AVX-512 reduce intrinsics start from _mm512_undefined_pd (a false
// maybe-uninitialized warning at every use).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
void BlockBoxes::build(const Real* x, const Real* y, Index n) {
    const Index nb = (n + kLanes - 1) / kLanes;
    const auto sz = static_cast<std::size_t>(nb);
    x0.resize(sz), x1.resize(sz), y0.resize(sz), y1.resize(sz);
    Real* WCMPS_RESTRICT a = x0.data();
    Real* WCMPS_RESTRICT b = x1.data();
    Real* WCMPS_RESTRICT c = y0.data();
    Real* WCMPS_RESTRICT d = y1.data();
#pragma omp parallel for default(none) firstprivate(x, y, n, nb, a, b, c, d) schedule(static)
    for (Index k = 0; k < nb; ++k) {
        constexpr Index kL = kRangeAlignment;  // kLanes (default(none) does not see it)
        const Index j0 = k * kL, m = std::min<Index>(kL, n - j0);
        const Real q = std::numeric_limits<Real>::quiet_NaN();
#if defined(__AVX512F__)
        // A NaN coordinate makes its box NaN, and every target keeps a NaN box
        // (for_each_candidate_culled). Lanes past the array end repeat the first particle.
        const auto lm = static_cast<__mmask8>((1u << m) - 1u);
        const __m512d vx = _mm512_mask_loadu_pd(_mm512_set1_pd(x[j0]), lm, x + j0);
        const __m512d vy = _mm512_mask_loadu_pd(_mm512_set1_pd(y[j0]), lm, y + j0);
        const bool nan = (_mm512_cmp_pd_mask(vx, vx, _CMP_UNORD_Q) |
                          _mm512_cmp_pd_mask(vy, vy, _CMP_UNORD_Q)) != 0;
        a[k] = nan ? q : _mm512_reduce_min_pd(vx), b[k] = nan ? q : _mm512_reduce_max_pd(vx);
        c[k] = nan ? q : _mm512_reduce_min_pd(vy), d[k] = nan ? q : _mm512_reduce_max_pd(vy);
#else
        Real lx = x[j0], hx = x[j0], ly = y[j0], hy = y[j0];
        bool nan = false;
        for (Index j = j0; j < j0 + m; ++j) {
            nan |= x[j] != x[j] || y[j] != y[j];
            lx = std::min(lx, x[j]), hx = std::max(hx, x[j]);
            ly = std::min(ly, y[j]), hy = std::max(hy, y[j]);
        }
        a[k] = nan ? q : lx, b[k] = nan ? q : hx, c[k] = nan ? q : ly, d[k] = nan ? q : hy;
#endif
    }
}

#pragma GCC diagnostic pop

void StencilBlocks::load(const CellListView& cells, const BlockBoxes& bb, Index c) {
    cell = c;
    tail_begin = tail_end = 0;
    const std::span<const IndexRange> st = cells.cell_stencil(c);
    std::size_t total = 0;
    for (const IndexRange r : st)
        total += static_cast<std::size_t>((r.end - r.begin) / kLanes);
    if (block.size() < total) {
        block.resize(total), x0.resize(total), x1.resize(total), y0.resize(total), y1.resize(total);
        kept.resize(total + kLanes);  // a compress writes 8 slots past the last kept one
    }
    std::size_t m = 0;
    for (const IndexRange r : st) {
        const Index nbr = (r.end - r.begin) / kLanes;  // whole blocks of this range
        const auto k0 = static_cast<std::size_t>(r.begin / kLanes);
#if defined(__AVX512F__) && defined(__AVX512VL__)
        // Eight boxes per masked copy (a range holds about 2-3 blocks): 1-4 % faster over the
        // pass than std::copy_n per range (10^5, 1 thread, interleaved A/B).
        const __m256i iota = _mm256_setr_epi32(0, 8, 16, 24, 32, 40, 48, 56);
        for (Index b = 0; b < nbr; b += kLanes) {
            const auto lm = static_cast<__mmask8>((1u << std::min<Index>(kLanes, nbr - b)) - 1u);
            const std::size_t src = k0 + static_cast<std::size_t>(b),
                              dst = m + static_cast<std::size_t>(b);
            _mm512_mask_storeu_pd(x0.data() + dst, lm,
                                  _mm512_maskz_loadu_pd(lm, bb.x0.data() + src));
            _mm512_mask_storeu_pd(x1.data() + dst, lm,
                                  _mm512_maskz_loadu_pd(lm, bb.x1.data() + src));
            _mm512_mask_storeu_pd(y0.data() + dst, lm,
                                  _mm512_maskz_loadu_pd(lm, bb.y0.data() + src));
            _mm512_mask_storeu_pd(y1.data() + dst, lm,
                                  _mm512_maskz_loadu_pd(lm, bb.y1.data() + src));
            _mm256_mask_storeu_epi32(
                block.data() + dst, lm,
                _mm256_add_epi32(_mm256_set1_epi32(r.begin + b * kLanes), iota));
        }
#else
        for (Index b = 0; b < nbr; ++b) {
            const std::size_t src = k0 + static_cast<std::size_t>(b),
                              dst = m + static_cast<std::size_t>(b);
            block[dst] = r.begin + b * kLanes;
            x0[dst] = bb.x0[src], x1[dst] = bb.x1[src], y0[dst] = bb.y0[src], y1[dst] = bb.y1[src];
        }
#endif
        m += static_cast<std::size_t>(nbr);
        if (r.begin + nbr * kLanes < r.end) tail_begin = r.begin + nbr * kLanes, tail_end = r.end;
    }
    nblocks = static_cast<int>(m);
}

CulledPass::CulledPass(const Real* x, const Real* y, Index n)
    : blocks_(static_cast<std::size_t>(omp_get_max_threads())) {
    boxes_.build(x, y, n);
}

StencilBlocks& CulledPass::blocks_of_this_thread() {
    return blocks_[static_cast<std::size_t>(omp_get_thread_num())];
}

namespace {
/// The buffers of the calling thread's FloatCopies objects, innermost last.
std::vector<std::vector<float>>& float_pool() {
    static thread_local std::vector<std::vector<float>> pool;
    return pool;
}
std::size_t& float_pool_used() {
    static thread_local std::size_t used = 0;
    return used;
}
}  // namespace

float* FloatCopies::take() {
    auto& pool = float_pool();
    std::size_t& used = float_pool_used();
    if (used == pool.size()) pool.emplace_back();
    std::vector<float>& b = pool[used++];
    b.resize(static_cast<std::size_t>(n_));  // zero-fills only what it adds
    return b.data();
}

FloatCopies::FloatCopies(const Real* x, const Real* y, Index n, std::initializer_list<Source> more)
    : n_(n), first_(float_pool_used()) {
    if (more.size() > static_cast<std::size_t>(kMaxFields))
        throw std::invalid_argument("FloatCopies: more than kMaxFields fields");
    x_ = take();
    y_ = take();
    const Real* src[kMaxFields] = {};
    Shift shift[kMaxFields] = {};
    int nf = 0;
    for (const Source& m : more) {
        src[nf] = m.a;
        shift[nf] = m.a != nullptr ? m.shift : Shift::None;
        if (m.a) fields_[nf] = take();
        ++nf;
    }
    const Real inf = std::numeric_limits<Real>::infinity();
    Real x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
    Real lo[kMaxFields], hi[kMaxFields];
    for (int k = 0; k < kMaxFields; ++k)
        lo[k] = inf, hi[k] = -inf;
    float* fx = x_;
    float* fy = y_;
    float* const* dst = fields_;
#pragma omp parallel default(none) shared(x0, x1, y0, y1, lo, hi) \
    firstprivate(x, y, n, nf, src, shift, fx, fy, dst, inf)
    {
#pragma omp for reduction(min                                                             \
                          : x0, y0, lo[:kMaxFields]) reduction(max                        \
                                                               : x1, y1, hi[:kMaxFields]) \
    schedule(static)
        for (Index i = 0; i < n; ++i) {
            x0 = std::min(x0, x[i]);
            x1 = std::max(x1, x[i]);
            y0 = std::min(y0, y[i]);
            y1 = std::max(y1, y[i]);
            for (int k = 0; k < nf; ++k)
                if (shift[k] != Shift::None) {
                    lo[k] = std::min(lo[k], src[k][i]);
                    hi[k] = std::max(hi[k], src[k][i]);
                }
        }
        // The implicit barrier of the loop above has combined the reductions. min and max are
        // exact, so the shifts do not depend on the thread count; a NaN is skipped by them and
        // stays NaN in its copy.
        const Real cx = n > 0 && x0 <= x1 ? Real(0.5) * (x0 + x1) : Real(0);
        const Real cy = n > 0 && y0 <= y1 ? Real(0.5) * (y0 + y1) : Real(0);
#pragma omp for schedule(static) nowait
        for (Index i = 0; i < n; ++i) {
            fx[i] = static_cast<float>(x[i] - cx);
            fy[i] = static_cast<float>(y[i] - cy);
        }
        for (int k = 0; k < nf; ++k) {
            if (!src[k]) continue;
            const Real* WCMPS_RESTRICT a = src[k];
            float* WCMPS_RESTRICT f = dst[k];
            const bool seen = lo[k] <= hi[k];
            const Real s = !seen                       ? Real(0)
                           : shift[k] == Shift::Max    ? hi[k]
                           : shift[k] == Shift::Centre ? Real(0.5) * (lo[k] + hi[k])
                                                       : Real(0);
#pragma omp for schedule(static) nowait
            for (Index i = 0; i < n; ++i)
                f[i] = static_cast<float>(a[i] - s);
        }
    }
}

FloatCopies::~FloatCopies() {
    float_pool_used() = first_;
}

}  // namespace wcmps::kernels::detail
