// SPDX-License-Identifier: MIT
/// \file
/// \brief Owning structure-of-arrays storage of all particles, one aligned array per field.
#pragma once

#include "engine/core/aligned.hpp"
#include "engine/core/fields.hpp"
#include "engine/core/types.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace wcmps {

class ParticleStore {
  public:
    ParticleStore() = default;
    explicit ParticleStore(Index n) { resize(n); }

    Index size() const { return size_; }
    /// Resize every field; new entries are zero.
    void resize(Index n);
    /// Room for n particles in every field without reallocation (a scene's particles are
    /// appended one by one: growing 40 arrays at a time cost 60 % of building 10^6).
    void reserve(Index n);

    Real* data(RealField f) { return real_[static_cast<int>(f)].data(); }
    const Real* data(RealField f) const { return real_[static_cast<int>(f)].data(); }
    std::int32_t* data(IntField f) { return int_[static_cast<int>(f)].data(); }
    const std::int32_t* data(IntField f) const { return int_[static_cast<int>(f)].data(); }

    std::span<Real> span(RealField f) { return {data(f), static_cast<std::size_t>(size_)}; }
    std::span<const Real> span(RealField f) const {
        return {data(f), static_cast<std::size_t>(size_)};
    }
    std::span<std::int32_t> span(IntField f) { return {data(f), static_cast<std::size_t>(size_)}; }
    std::span<const std::int32_t> span(IntField f) const {
        return {data(f), static_cast<std::size_t>(size_)};
    }

    /// Apply a gather permutation, new[i] = old[perm[i]], to every field whose role is
    /// Persistent (or to every field when `all_fields`). perm must be a permutation of [0, size).
    void reorder(std::span<const Index> perm, bool all_fields = false);

    /// Copy size and every non-scratch field (Persistent and Derived) of `src`.
    void copy_state_from(const ParticleStore& src);

    /// Keep only the particles with keep[i] != 0 (order preserved) in every field.
    void compact(std::span<const std::uint8_t> keep);

    /// Append one particle; all fields zero except the ones given.
    Index append(Kind kind, Real x, Real y, std::int32_t body);

  private:
    Index size_ = 0;
    std::array<AlignedVector<Real>, kNumRealFields> real_;
    std::array<AlignedVector<std::int32_t>, kNumIntFields> int_;
    // reorder()'s spare storage of each type (it rotates along the fields it permutes).
    AlignedVector<Real> spare_real_;
    AlignedVector<std::int32_t> spare_int_;
};

}  // namespace wcmps
