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
void permute_into(const T* WCMPS_RESTRICT src, T* WCMPS_RESTRICT dst, const Index* perm, Index n) {
    for (Index i = 0; i < n; ++i)
        dst[i] = src[perm[i]];
}
}  // namespace

void ParticleStore::reorder(std::span<const Index> perm, bool all_fields) {
    if (static_cast<Index>(perm.size()) != size_)
        throw std::logic_error("ParticleStore::reorder: permutation size mismatch");
    // Whole fields per thread, in one parallel region: a time step permutes some 30 fields,
    // and at 10^4 particles one parallel loop per field cost more in forks and joins than the
    // copies themselves (the sort was slower on 2 threads than on 1).
    std::array<int, kNumRealFields + kNumIntFields> todo{};
    int count = 0;
    for (int f = 0; f < kNumRealFields; ++f)
        if (all_fields || kRealFieldInfo[f].role == FieldRole::Persistent) todo[count++] = f;
    for (int f = 0; f < kNumIntFields; ++f)
        if (all_fields || kIntFieldInfo[f].role == FieldRole::Persistent)
            todo[count++] = kNumRealFields + f;
    const int nt = std::max(1, std::min(omp_get_max_threads(), count));
    if (static_cast<int>(tmp_real_.size()) < nt) tmp_real_.resize(static_cast<std::size_t>(nt));
    if (static_cast<int>(tmp_int_.size()) < nt) tmp_int_.resize(static_cast<std::size_t>(nt));
    const Index* p = perm.data();
    const Index n = size_;
#pragma omp parallel for default(none) shared(todo, count, p, n) num_threads(nt) schedule(static, 1)
    for (int k = 0; k < count; ++k) {
        const int t = omp_get_thread_num();
        const int f = todo[static_cast<std::size_t>(k)];
        if (f < kNumRealFields) {
            AlignedVector<Real>& tmp = tmp_real_[static_cast<std::size_t>(t)];
            tmp.resize(static_cast<std::size_t>(n));
            permute_into(real_[f].data(), tmp.data(), p, n);
            std::swap(real_[f], tmp);
        } else {
            AlignedVector<std::int32_t>& tmp = tmp_int_[static_cast<std::size_t>(t)];
            tmp.resize(static_cast<std::size_t>(n));
            permute_into(int_[f - kNumRealFields].data(), tmp.data(), p, n);
            std::swap(int_[f - kNumRealFields], tmp);
        }
    }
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
