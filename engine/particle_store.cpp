// SPDX-License-Identifier: MIT
#include "engine/particle_store.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <utility>

namespace wcmps {

void ParticleStore::resize(Index n) {
    for (auto& a : real_)
        a.resize(static_cast<std::size_t>(n), Real(0));
    for (auto& a : int_)
        a.resize(static_cast<std::size_t>(n), 0);
    size_ = n;
}

namespace {
template <class T>
void permute_into(const T* WCMPS_RESTRICT src, T* WCMPS_RESTRICT dst, const Index* perm,
                  Index begin, Index end) {
    for (Index i = begin; i < end; ++i)
        dst[i] = src[perm[i]];
}
/// Particles per chunk of reorder(): the chunk's permutation (16 kB) stays in L1 while every
/// field gathers through it.
constexpr Index kReorderChunk = 4096;
}  // namespace

void ParticleStore::reorder(std::span<const Index> perm, bool all_fields) {
    if (static_cast<Index>(perm.size()) != size_)
        throw std::logic_error("ParticleStore::reorder: permutation size mismatch");
    // One parallel region over chunks of particles, every field of a chunk in turn: the
    // permutation is read once per chunk, not once per field, and the threads share the work
    // evenly whatever the number of fields (whole fields per thread left one thread with 8 of
    // 15 fields).
    std::array<Real*, kNumRealFields> rs{}, rd{};
    std::array<std::int32_t*, kNumIntFields> is{}, id{};
    int nr = 0, ni = 0;
    const auto n = static_cast<std::size_t>(size_);
    for (int f = 0; f < kNumRealFields; ++f)
        if (all_fields || kRealFieldInfo[f].role == FieldRole::Persistent) {
            tmp_real_[f].resize(n);
            rs[nr] = real_[f].data(), rd[nr++] = tmp_real_[f].data();
        }
    for (int f = 0; f < kNumIntFields; ++f)
        if (all_fields || kIntFieldInfo[f].role == FieldRole::Persistent) {
            tmp_int_[f].resize(n);
            is[ni] = int_[f].data(), id[ni++] = tmp_int_[f].data();
        }
    const Index* p = perm.data();
    const Index m = size_;
#pragma omp parallel for default(none) shared(rs, rd, is, id, nr, ni, p, m) schedule(static)
    for (Index b = 0; b < m; b += kReorderChunk) {
        const Index e = std::min(m, b + kReorderChunk);
        for (int k = 0; k < nr; ++k)
            permute_into(rs[k], rd[k], p, b, e);
        for (int k = 0; k < ni; ++k)
            permute_into(is[k], id[k], p, b, e);
    }
    for (int f = 0; f < kNumRealFields; ++f)
        if (all_fields || kRealFieldInfo[f].role == FieldRole::Persistent)
            std::swap(real_[f], tmp_real_[f]);
    for (int f = 0; f < kNumIntFields; ++f)
        if (all_fields || kIntFieldInfo[f].role == FieldRole::Persistent)
            std::swap(int_[f], tmp_int_[f]);
}

void ParticleStore::copy_state_from(const ParticleStore& src) {
    resize(src.size_);
    for (int f = 0; f < kNumRealFields; ++f)
        if (kRealFieldInfo[f].role != FieldRole::Scratch) real_[f] = src.real_[f];
    for (int f = 0; f < kNumIntFields; ++f)
        if (kIntFieldInfo[f].role != FieldRole::Scratch) int_[f] = src.int_[f];
}

void ParticleStore::compact(std::span<const std::uint8_t> keep) {
    if (static_cast<Index>(keep.size()) != size_)
        throw std::logic_error("ParticleStore::compact: mask size mismatch");
    Index m = 0;
    for (Index i = 0; i < size_; ++i) {
        if (!keep[static_cast<std::size_t>(i)]) continue;
        if (m != i) {
            for (auto& a : real_)
                a[static_cast<std::size_t>(m)] = a[static_cast<std::size_t>(i)];
            for (auto& a : int_)
                a[static_cast<std::size_t>(m)] = a[static_cast<std::size_t>(i)];
        }
        ++m;
    }
    resize(m);
}

Index ParticleStore::append(Kind kind, Real x, Real y, std::int32_t body) {
    const Index i = size_;
    resize(size_ + 1);
    const auto k = static_cast<std::size_t>(i);
    real_[static_cast<int>(RealField::X)][k] = x;
    real_[static_cast<int>(RealField::Y)][k] = y;
    int_[static_cast<int>(IntField::Kind)][k] = static_cast<std::int32_t>(kind);
    int_[static_cast<int>(IntField::Id)][k] = i;
    int_[static_cast<int>(IntField::Body)][k] = body;
    return i;
}

}  // namespace wcmps
