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

void ParticleStore::reorder(std::span<const Index> perm, bool all_fields) {
    if (static_cast<Index>(perm.size()) != size_)
        throw std::logic_error("ParticleStore::reorder: permutation size mismatch");
    // Field by field, each split over the threads, in one parallel region: each field is
    // gathered into the storage of the field before it (the first into a spare array), which
    // that field's gather has just read, so that the writes find their lines in cache; the
    // storages rotate along the fields afterwards. (Whole fields per thread gave one thread 8
    // of 15 fields; one spare per field wrote to cold memory, 1.7x slower on a shuffled order.)
    std::array<int, kNumRealFields> fr{};
    std::array<int, kNumIntFields> fi{};
    int nr = 0, ni = 0;
    for (int f = 0; f < kNumRealFields; ++f)
        if (all_fields || kRealFieldInfo[f].role == FieldRole::Persistent) fr[nr++] = f;
    for (int f = 0; f < kNumIntFields; ++f)
        if (all_fields || kIntFieldInfo[f].role == FieldRole::Persistent) fi[ni++] = f;
    const auto n = static_cast<std::size_t>(size_);
    spare_real_.resize(n);
    spare_int_.resize(n);
    std::array<const Real*, kNumRealFields> rs{};
    std::array<Real*, kNumRealFields> rd{};
    std::array<const std::int32_t*, kNumIntFields> is{};
    std::array<std::int32_t*, kNumIntFields> id{};
    for (int k = 0; k < nr; ++k) {
        rs[k] = real_[fr[k]].data();
        rd[k] = k == 0 ? spare_real_.data() : real_[fr[k - 1]].data();
    }
    for (int k = 0; k < ni; ++k) {
        is[k] = int_[fi[k]].data();
        id[k] = k == 0 ? spare_int_.data() : int_[fi[k - 1]].data();
    }
    const Index* p = perm.data();
    const Index m = size_;
#pragma omp parallel default(none) shared(rs, rd, is, id, nr, ni, p, m)
    {
        // The implicit barrier of each loop: field k - 1 is read whole before field k
        // overwrites its storage.
        for (int k = 0; k < nr; ++k) {
#pragma omp for schedule(static)
            for (Index i = 0; i < m; ++i)
                rd[k][i] = rs[k][p[i]];
        }
        for (int k = 0; k < ni; ++k) {
#pragma omp for schedule(static)
            for (Index i = 0; i < m; ++i)
                id[k][i] = is[k][p[i]];
        }
    }
    // Field k now lives in the storage of field k - 1 (field 0 in the spare); the last field's
    // old storage becomes the spare.
    for (int k = 0; k < nr; ++k)
        std::swap(spare_real_, real_[fr[k]]);
    for (int k = 0; k < ni; ++k)
        std::swap(spare_int_, int_[fi[k]]);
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

void ParticleStore::reserve(Index n) {
    for (auto& a : real_)
        a.reserve(static_cast<std::size_t>(n));
    for (auto& a : int_)
        a.reserve(static_cast<std::size_t>(n));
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
