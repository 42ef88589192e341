// SPDX-License-Identifier: MIT
#include "engine/particle_store.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

namespace wcmps {

namespace {
/// Fill every field of particle i with a value that encodes (field, id).
void fill(ParticleStore& s) {
    for (Index i = 0; i < s.size(); ++i) {
        for (int f = 0; f < kNumRealFields; ++f)
            s.data(static_cast<RealField>(f))[i] = 1000.0 * f + i;
        for (int f = 0; f < kNumIntFields; ++f)
            s.data(static_cast<IntField>(f))[i] = 1000 * f + i;
    }
}
}  // namespace

TEST(ParticleStore, ArraysAre64ByteAligned) {
    ParticleStore s(37);
    for (int f = 0; f < kNumRealFields; ++f)
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(s.data(static_cast<RealField>(f))) % 64, 0u);
}

TEST(ParticleStore, ReorderPermutesEveryPersistentFieldConsistently) {
    ParticleStore s(5);
    fill(s);
    const std::vector<Index> perm{3, 0, 4, 1, 2};
    s.reorder(perm);
    for (Index i = 0; i < 5; ++i) {
        for (int f = 0; f < kNumRealFields; ++f) {
            const Real v = s.data(static_cast<RealField>(f))[i];
            if (kRealFieldInfo[f].role == FieldRole::Persistent) {
                EXPECT_EQ(v, 1000.0 * f + perm[i]) << kRealFieldInfo[f].name;
            } else {
                EXPECT_EQ(v, 1000.0 * f + i) << "non-persistent " << kRealFieldInfo[f].name;
            }
        }
        for (int f = 0; f < kNumIntFields; ++f) {
            const auto v = s.data(static_cast<IntField>(f))[i];
            if (kIntFieldInfo[f].role == FieldRole::Persistent) {
                EXPECT_EQ(v, 1000 * f + perm[i]) << kIntFieldInfo[f].name;
            }
        }
    }
}

// reorder() gathers each field, split over the threads, into the storage of the field before it
// (the first into a spare) and then rotates the storages along the fields: twice in a row (the
// second reorder starts from the rotated storages), over a size that no thread split divides
// evenly, on 1 and 2 threads, every persistent field must be the plain gather of the composed
// permutation.
TEST(ParticleStore, ReorderOverManyChunksIsThePlainGatherOnAnyThreadCount) {
    const Index n = 3 * 4096 + 17;
    std::vector<Index> p1(static_cast<std::size_t>(n)), p2(p1.size());
    std::iota(p1.begin(), p1.end(), 0);
    std::iota(p2.begin(), p2.end(), 0);
    std::shuffle(p1.begin(), p1.end(), std::mt19937(1));
    std::shuffle(p2.begin(), p2.end(), std::mt19937(2));
    const int nt = omp_get_max_threads();
    for (const int threads : {1, 2}) {
        omp_set_num_threads(threads);
        ParticleStore s(n);
        fill(s);
        s.reorder(p1);
        s.reorder(p2);
        for (Index i = 0; i < n; ++i) {
            const Index src = p1[static_cast<std::size_t>(p2[static_cast<std::size_t>(i)])];
            for (int f = 0; f < kNumRealFields; ++f) {
                if (kRealFieldInfo[f].role != FieldRole::Persistent) continue;
                ASSERT_EQ(s.data(static_cast<RealField>(f))[i], 1000.0 * f + src)
                    << kRealFieldInfo[f].name << " " << i << " threads " << threads;
            }
            for (int f = 0; f < kNumIntFields; ++f) {
                if (kIntFieldInfo[f].role != FieldRole::Persistent) continue;
                ASSERT_EQ(s.data(static_cast<IntField>(f))[i], 1000 * f + src)
                    << kIntFieldInfo[f].name << " " << i << " threads " << threads;
            }
        }
    }
    omp_set_num_threads(nt);
}

TEST(ParticleStore, ReorderAllFieldsPermutesScratchToo) {
    ParticleStore s(4);
    fill(s);
    const std::vector<Index> perm{2, 3, 1, 0};
    s.reorder(perm, true);
    for (Index i = 0; i < 4; ++i)
        for (int f = 0; f < kNumRealFields; ++f)
            EXPECT_EQ(s.data(static_cast<RealField>(f))[i], 1000.0 * f + perm[i]);
}

TEST(ParticleStore, ReorderRejectsWrongSize) {
    ParticleStore s(3);
    const std::vector<Index> perm{0, 1};
    EXPECT_THROW(s.reorder(perm), std::logic_error);
}

TEST(ParticleStore, CompactKeepsOrderOfRemainingParticles) {
    ParticleStore s(6);
    fill(s);
    const std::vector<std::uint8_t> keep{1, 0, 1, 1, 0, 1};
    s.compact(keep);
    ASSERT_EQ(s.size(), 4);
    const std::vector<Index> left{0, 2, 3, 5};
    for (Index i = 0; i < 4; ++i) {
        EXPECT_EQ(s.data(RealField::P)[i], 1000.0 * static_cast<int>(RealField::P) + left[i]);
        EXPECT_EQ(s.data(IntField::Id)[i], 1000 * static_cast<int>(IntField::Id) + left[i]);
    }
}

TEST(ParticleStore, AppendAssignsIdsInCreationOrder) {
    ParticleStore s;
    s.append(Kind::Fluid, 1.0, 2.0, -1);
    s.append(Kind::Wall, 3.0, 4.0, 0);
    ASSERT_EQ(s.size(), 2);
    EXPECT_EQ(s.data(IntField::Id)[1], 1);
    EXPECT_EQ(s.data(IntField::Kind)[1], kWall);
    EXPECT_EQ(s.data(RealField::Y)[1], 4.0);
}

TEST(Fields, RegistryHasUniqueNamesAndUnits) {
    for (int a = 0; a < kNumRealFields; ++a) {
        EXPECT_FALSE(kRealFieldInfo[a].unit.empty()) << kRealFieldInfo[a].name;
        for (int b = a + 1; b < kNumRealFields; ++b)
            EXPECT_NE(kRealFieldInfo[a].name, kRealFieldInfo[b].name);
    }
}

}  // namespace wcmps
