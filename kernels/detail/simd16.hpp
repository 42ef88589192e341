// SPDX-License-Identifier: MIT
/// \file
/// \brief Sixteen single-precision lanes, the vector of the single-precision neighbour passes
/// (solver.precision = "single"): one AVX-512 register where the build has AVX-512F, else a
/// plain array whose loops the compiler vectorises as it can (same results up to the
/// contraction of a * b + c).
///
/// Why 16 lanes and not 8: on AMD Zen 4 (this project's machine) an 8-lane float vector (ymm)
/// costs what an 8-lane double one (zmm) does, so single precision pays only in a whole 512-bit
/// register: with 8 float lanes the pressure gradient gained nothing over double
/// (docs/notebook/2026-12-24-issue24-single-precision.md).
#pragma once

#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace wcmps::kernels::detail::simd {

inline constexpr int kWidth = 16;

#if defined(__AVX512F__)
using F = __m512;     ///< 16 floats
using M = __mmask16;  ///< one bit per lane

inline F set1(float a) {
    return _mm512_set1_ps(a);
}
inline F zero() {
    return _mm512_setzero_ps();
}
inline F add(F a, F b) {
    return _mm512_add_ps(a, b);
}
inline F sub(F a, F b) {
    return _mm512_sub_ps(a, b);
}
inline F mul(F a, F b) {
    return _mm512_mul_ps(a, b);
}
inline F div(F a, F b) {
    return _mm512_div_ps(a, b);
}
// The maskz forms with every lane set: GCC 12's unmasked forms start from an undefined vector
// and warn (maybe-uninitialized).
inline F sqrt(F a) {
    return _mm512_maskz_sqrt_ps(static_cast<M>(0xFFFF), a);
}
inline F min(F a, F b) {
    return _mm512_maskz_min_ps(static_cast<M>(0xFFFF), a, b);
}
/// max(a, 0) that keeps a NaN (as std::max(a, 0.0f)): vmaxps returns its second operand when
/// either is NaN.
inline F max0(F a) {
    return _mm512_maskz_max_ps(static_cast<M>(0xFFFF), _mm512_setzero_ps(), a);
}
/// a * b + c, fused
inline F fma(F a, F b, F c) {
    return _mm512_fmadd_ps(a, b, c);
}
/// c - a * b, fused
inline F fnma(F a, F b, F c) {
    return _mm512_fnmadd_ps(a, b, c);
}
/// Lanes of m where a < b (ordered: a NaN lane is false).
inline M lt(M m, F a, F b) {
    return _mm512_mask_cmp_ps_mask(m, a, b, _CMP_LT_OQ);
}
inline M gt(M m, F a, F b) {
    return _mm512_mask_cmp_ps_mask(m, a, b, _CMP_GT_OQ);
}
inline M le(M m, F a, F b) {
    return _mm512_mask_cmp_ps_mask(m, a, b, _CMP_LE_OQ);
}
inline M eq(M m, F a, F b) {
    return _mm512_mask_cmp_ps_mask(m, a, b, _CMP_EQ_OQ);
}
/// a where m, else 0
inline F keep(M m, F a) {
    return _mm512_maskz_mov_ps(m, a);
}
/// a where m, else b
inline F blend(M m, F a, F b) {
    return _mm512_mask_blend_ps(m, b, a);
}
/// The lanes, for the reductions below (once per target).
inline void store(F a, float* out) {
    _mm512_storeu_ps(out, a);
}
/// Lanes 0-7 from a + j0, lanes 8-15 from a + j1.
inline F load_pair(const float* a, std::int64_t j0, std::int64_t j1) {
    // The mask forms throughout: GCC 12's unmasked insert starts from an undefined vector.
    const __m512d lo = _mm512_castps_pd(_mm512_maskz_loadu_ps(static_cast<M>(0x00FF), a + j0));
    const __m256d hi = _mm256_castps_pd(_mm256_loadu_ps(a + j1));
    return _mm512_castpd_ps(_mm512_mask_insertf64x4(lo, static_cast<__mmask8>(0xFF), lo, hi, 1));
}
/// Lanes 0-7 from a + j0, the others 0.
inline F load_low(const float* a, std::int64_t j0) {
    return _mm512_maskz_loadu_ps(static_cast<M>(0x00FF), a + j0);
}
#else
struct F {
    float v[kWidth];
};
using M = std::uint32_t;

inline F set1(float a) {
    F r;
    for (int l = 0; l < kWidth; ++l)
        r.v[l] = a;
    return r;
}
inline F zero() {
    return set1(0.0f);
}
template <class Op>
inline F map2(F a, F b, Op op) {
    F r;
    for (int l = 0; l < kWidth; ++l)
        r.v[l] = op(a.v[l], b.v[l]);
    return r;
}
inline F add(F a, F b) {
    return map2(a, b, [](float p, float q) { return p + q; });
}
inline F sub(F a, F b) {
    return map2(a, b, [](float p, float q) { return p - q; });
}
inline F mul(F a, F b) {
    return map2(a, b, [](float p, float q) { return p * q; });
}
inline F div(F a, F b) {
    return map2(a, b, [](float p, float q) { return p / q; });
}
inline F min(F a, F b) {
    return map2(a, b, [](float p, float q) { return q < p ? q : p; });
}
inline F max0(F a) {
    F r;
    for (int l = 0; l < kWidth; ++l)
        r.v[l] = a.v[l] < 0.0f ? 0.0f : a.v[l];  // NaN kept
    return r;
}
inline F sqrt(F a) {
    F r;
    for (int l = 0; l < kWidth; ++l)
        r.v[l] = std::sqrt(a.v[l]);
    return r;
}
inline F fma(F a, F b, F c) {
    return add(mul(a, b), c);
}
inline F fnma(F a, F b, F c) {
    return sub(c, mul(a, b));
}
inline M lt(M m, F a, F b) {
    M r = 0;
    for (int l = 0; l < kWidth; ++l)
        r |= (a.v[l] < b.v[l] ? 1u : 0u) << l;
    return r & m;
}
inline M gt(M m, F a, F b) {
    return lt(m, b, a);
}
inline M le(M m, F a, F b) {
    M r = 0;
    for (int l = 0; l < kWidth; ++l)
        r |= (a.v[l] <= b.v[l] ? 1u : 0u) << l;
    return r & m;
}
inline M eq(M m, F a, F b) {
    M r = 0;
    for (int l = 0; l < kWidth; ++l)
        r |= (a.v[l] == b.v[l] ? 1u : 0u) << l;
    return r & m;
}
inline F keep(M m, F a) {
    F r;
    for (int l = 0; l < kWidth; ++l)
        r.v[l] = (m >> l) & 1u ? a.v[l] : 0.0f;
    return r;
}
inline F blend(M m, F a, F b) {
    F r;
    for (int l = 0; l < kWidth; ++l)
        r.v[l] = (m >> l) & 1u ? a.v[l] : b.v[l];
    return r;
}
inline void store(F a, float* out) {
    for (int l = 0; l < kWidth; ++l)
        out[l] = a.v[l];
}
inline F load_pair(const float* a, std::int64_t j0, std::int64_t j1) {
    F r;
    for (int l = 0; l < kWidth / 2; ++l) {
        r.v[l] = a[j0 + l];
        r.v[l + kWidth / 2] = a[j1 + l];
    }
    return r;
}
inline F load_low(const float* a, std::int64_t j0) {
    F r = zero();
    for (int l = 0; l < kWidth / 2; ++l)
        r.v[l] = a[j0 + l];
    return r;
}
#endif

/// The sum of the lanes, pairwise in a fixed order (lane l with l + 8, then l + 4, l + 2,
/// l + 1), the same in both forms of F: reproducible.
#if defined(__AVX512F__)
namespace detail16 {
inline __m128 halves(F a, bool is_min) {
    // The mask form of the extract: GCC 12's unmasked one starts from an undefined vector.
    const __m512d d = _mm512_castps_pd(a);
    const auto all = static_cast<__mmask8>(0xF);
    const __m256 lo = _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(all, d, 0));
    const __m256 hi = _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(all, d, 1));
    const __m256 s8 = is_min ? _mm256_min_ps(lo, hi) : _mm256_add_ps(lo, hi);
    const __m128 l4 = _mm256_castps256_ps128(s8), h4 = _mm256_extractf128_ps(s8, 1);
    return is_min ? _mm_min_ps(l4, h4) : _mm_add_ps(l4, h4);
}
}  // namespace detail16
inline float sum(F a) {
    const __m128 s4 = detail16::halves(a, false);
    const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
    return _mm_cvtss_f32(_mm_add_ss(s2, _mm_shuffle_ps(s2, s2, 1)));
}
/// The sums of eight vectors at once, each in the order of sum() (so bit-identical to eight
/// calls of it): 128-bit chunks first across the vectors (two shuffles and an add per pair),
/// then within the chunks. About 25 operations against 8 x 9.
namespace detail16 {
/// The 128-bit chunks Lo of a, b (in _mm512_shuffle_f32x4's selector form) plus their chunks Hi.
/// The maskz form with every lane: GCC 12's unmasked shuffle starts from an undefined vector.
template <int Lo, int Hi>
inline F add_chunks(F a, F b) {
    const auto all = static_cast<M>(0xFFFF);
    return _mm512_add_ps(_mm512_maskz_shuffle_f32x4(all, a, b, Lo),
                         _mm512_maskz_shuffle_f32x4(all, a, b, Hi));
}
}  // namespace detail16
inline void sums8(const F (&v)[8], float* out) {
    const auto kAll16 = static_cast<M>(0xFFFF);
    F s[4], t[2];
    // [a0 a1 b0 b1] + [a2 a3 b2 b3]: chunks 0 + 2 and 1 + 3 of a and of b
    for (int k = 0; k < 4; ++k)
        s[k] = detail16::add_chunks<_MM_SHUFFLE(1, 0, 1, 0), _MM_SHUFFLE(3, 2, 3, 2)>(v[2 * k],
                                                                                      v[2 * k + 1]);
    // chunk c of t[k]: (chunk 0 + 2) + (chunk 1 + 3) of vector 4k + c
    for (int k = 0; k < 2; ++k)
        t[k] = detail16::add_chunks<_MM_SHUFFLE(2, 0, 2, 0), _MM_SHUFFLE(3, 1, 3, 1)>(s[2 * k],
                                                                                      s[2 * k + 1]);
    // Within each chunk [q0 q1 q2 q3] of t[0] (vectors 0-3) and t[1] (4-7): (q0 + q2) + (q1 + q3).
    const F x = _mm512_maskz_shuffle_ps(kAll16, t[0], t[1],
                                        _MM_SHUFFLE(1, 0, 1, 0));  // t0_0 t0_1 t1_0 t1_1
    const F y = _mm512_maskz_shuffle_ps(kAll16, t[0], t[1],
                                        _MM_SHUFFLE(3, 2, 3, 2));  // t0_2 t0_3 t1_2 t1_3
    const F z = _mm512_add_ps(x, y);
    const F r = _mm512_add_ps(z, _mm512_maskz_shuffle_ps(kAll16, z, z, _MM_SHUFFLE(2, 3, 0, 1)));
    float lanes[kWidth];
    _mm512_storeu_ps(lanes, r);
    for (int c = 0; c < 4; ++c) {
        out[c] = lanes[4 * c];
        out[c + 4] = lanes[4 * c + 2];
    }
}
/// The least lane (exact: no order to fix).
inline float min_of(F a) {
    const __m128 s4 = detail16::halves(a, true);
    const __m128 s2 = _mm_min_ps(s4, _mm_movehl_ps(s4, s4));
    return _mm_cvtss_f32(_mm_min_ss(s2, _mm_shuffle_ps(s2, s2, 1)));
}
#else
inline float sum(F a) {
    float t[kWidth];
    store(a, t);
    for (int w = kWidth / 2; w > 0; w /= 2)
        for (int l = 0; l < w; ++l)
            t[l] += t[l + w];
    return t[0];
}
inline void sums8(const F (&v)[8], float* out) {
    for (int k = 0; k < 8; ++k)
        out[k] = sum(v[k]);
}
inline float min_of(F a) {
    float t[kWidth];
    store(a, t);
    float m = t[0];
    for (int l = 1; l < kWidth; ++l)
        m = t[l] < m ? t[l] : m;
    return m;
}
#endif

inline constexpr M kAllLanes = static_cast<M>(0xFFFF);
inline constexpr M kLowLanes = static_cast<M>(0x00FF);
inline constexpr M kLane0 = static_cast<M>(0x0001);

}  // namespace wcmps::kernels::detail::simd
