// SPDX-License-Identifier: MIT
// The culled block loop (kernels/detail/neighbor_blocks.hpp) against the plain one: the same
// neighbours, bit-identical sums, NaN targets kept NaN, and stencils larger than its list.
#include "kernels/detail/neighbor_blocks.hpp"

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace wcmps::kernels::detail {
namespace {

/// Scattered particles: a uniform cloud over 1 x 0.5 m and a dense cluster (more than 128
/// blocks in one stencil), n not a multiple of the block size (leftovers at the array end).
struct Cloud {
    ParticleStore store;
    CellGrid grid;
    CellList cells;
    Real reach = 0.04;  // [m], the cells are 0.042 m
    explicit Cloud(Index n_uniform, Index n_cluster) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<Real> ux(0, 1), uy(0, 0.5), c(-0.01, 0.01);
        for (Index k = 0; k < n_uniform; ++k)
            store.append(Kind::Fluid, ux(rng), uy(rng), -1);
        for (Index k = 0; k < n_cluster; ++k)
            store.append(Kind::Fluid, 0.3 + c(rng), 0.2 + c(rng), -1);
        grid = CellGrid(-0.05, -0.05, 1.05, 0.55, 0.042, CellOrder::Morton);
        cells.sort_and_build(grid, store, store.data(RealField::X), store.data(RealField::Y), true);
    }
    const Real* x() const { return store.data(RealField::X); }
    const Real* y() const { return store.data(RealField::Y); }
};

/// A body whose terms are 0 beyond the reach (as every kernel's weight), with a term that
/// depends on j so that the order of the sum shows in its last bits.
struct Sums {
    Real s = 0;
    int count = 0;
};

template <bool kCulled>
Sums sum_of(const Cloud& cl, CulledPass& bb, Index i, Real xi, Real yi) {
    const Real* x = cl.x();
    const Real* y = cl.y();
    const Real r2max = cl.reach * cl.reach;
    Acc acc, cnt;
    auto body = [&](Index j, int l) {
        const Real dx = x[j] - xi, dy = y[j] - yi, r2 = dx * dx + dy * dy;
        const bool in = r2 < r2max;
        acc.v[l] += in ? Real((j * 2654435761u) % 1000u) * (r2max - r2) - dx : Real(0);
        cnt.v[l] += in ? Real(1) : Real(0);
    };
    if constexpr (kCulled)
        for_each_candidate_culled(cl.cells.view(), bb, i, xi, yi, r2max, body);
    else
        for_each_candidate(cl.cells.view(), i, body);
    return {acc.sum(), static_cast<int>(cnt.sum())};
}

bool same_bits(Real a, Real b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(NeighborBlocks, CulledLoopGivesTheSameNeighboursAndBitIdenticalSums) {
    const Cloud cl(20003, 3000);
    const Index n = cl.store.size();
    ASSERT_NE(n % kLanes, 0);
    CulledPass bb(cl.x(), cl.y(), n);
    int max_count = 0;
    for (Index i = 0; i < n; ++i) {
        const Sums a = sum_of<false>(cl, bb, i, cl.x()[i], cl.y()[i]);
        const Sums b = sum_of<true>(cl, bb, i, cl.x()[i], cl.y()[i]);
        ASSERT_EQ(a.count, b.count) << "particle " << i;
        ASSERT_TRUE(same_bits(a.s, b.s)) << "particle " << i << ": " << a.s << " vs " << b.s;
        max_count = std::max(max_count, a.count);
    }
    // The cluster puts far more than 128 blocks (1024 candidates) into one stencil: the
    // culled loop's list is flushed on the way.
    EXPECT_GT(max_count, 1500);
}

TEST(NeighborBlocks, BruteForceNeighbourCountMatches) {
    const Cloud cl(3001, 0);
    const Index n = cl.store.size();
    CulledPass bb(cl.x(), cl.y(), n);
    for (Index i = 0; i < n; i += 7) {
        int brute = 0;
        for (Index j = 0; j < n; ++j) {
            const Real dx = cl.x()[j] - cl.x()[i], dy = cl.y()[j] - cl.y()[i];
            brute += dx * dx + dy * dy < cl.reach * cl.reach;
        }
        EXPECT_EQ(sum_of<true>(cl, bb, i, cl.x()[i], cl.y()[i]).count, brute) << i;
    }
}

TEST(NeighborBlocks, NanTargetKeepsEveryBlockAndNanBoxesAreKept) {
    Cloud cl(5000, 0);
    const Index n = cl.store.size();
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
    // A NaN target visits every candidate: a sum with a NaN term per candidate stays NaN.
    CulledPass bb(cl.x(), cl.y(), n);
    Acc acc;
    int visited = 0, candidates = 0;
    for (const IndexRange r : cl.cells.view().stencil(100))
        candidates += r.end - r.begin;
    for_each_candidate_culled(cl.cells.view(), bb, 100, nan, Real(0.2), 0.0016, [&](Index, int l) {
        acc.v[l] += 1;
        ++visited;
    });
    EXPECT_EQ(visited, candidates);
    // A particle with a NaN coordinate makes its block's box NaN: every target keeps it.
    Real* x = cl.store.data(RealField::X);
    x[37] = nan;
    CulledPass bb2(cl.x(), cl.y(), n);
    const std::size_t k = 37 / kLanes;
    EXPECT_TRUE(std::isnan(bb2.boxes().x0[k]) && std::isnan(bb2.boxes().x1[k]) &&
                std::isnan(bb2.boxes().y0[k]) && std::isnan(bb2.boxes().y1[k]));
    EXPECT_FALSE(std::isnan(bb2.boxes().x0[k + 1]));
}

TEST(NeighborBlocks, BoxesBoundTheirBlocks) {
    const Cloud cl(1003, 0);
    const Index n = cl.store.size();
    CulledPass bb(cl.x(), cl.y(), n);
    ASSERT_EQ(bb.boxes().x0.size(), static_cast<std::size_t>((n + kLanes - 1) / kLanes));
    for (Index j = 0; j < n; ++j) {
        const std::size_t k = static_cast<std::size_t>(j / kLanes);
        EXPECT_LE(bb.boxes().x0[k], cl.x()[j]);
        EXPECT_GE(bb.boxes().x1[k], cl.x()[j]);
        EXPECT_LE(bb.boxes().y0[k], cl.y()[j]);
        EXPECT_GE(bb.boxes().y1[k], cl.y()[j]);
    }
}

}  // namespace
}  // namespace wcmps::kernels::detail
