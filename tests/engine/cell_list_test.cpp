// SPDX-License-Identifier: MIT
#include "engine/cell_list.hpp"

#include "engine/particle_store.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace wcmps {

namespace {
ParticleStore random_particles(Index n, Real lx, Real ly, unsigned seed) {
    ParticleStore s;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<Real> ux(0, lx), uy(0, ly);
    for (Index i = 0; i < n; ++i)
        s.append(Kind::Fluid, ux(rng), uy(rng), -1);
    return s;
}
}  // namespace

TEST(CellList, FindsExactlyTheBruteForceNeighbourSet) {
    for (const CellOrder order : {CellOrder::Morton, CellOrder::RowMajor}) {
        ParticleStore s = random_particles(1500, 1.0, 0.6, 11);
        const Real h = 0.047;
        const CellGrid grid(-0.01, -0.01, 1.01, 0.61, h, order);
        CellList cl;
        ASSERT_TRUE(
            cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y)).outside.empty());
        const Real* x = s.data(RealField::X);
        const Real* y = s.data(RealField::Y);
        const CellListView v = cl.view();
        for (Index i = 0; i < s.size(); ++i) {
            std::set<Index> found, brute;
            for (const IndexRange r : v.stencil(i))
                for (Index j = r.begin; j < r.end; ++j)
                    if (j != i &&
                        (x[j] - x[i]) * (x[j] - x[i]) + (y[j] - y[i]) * (y[j] - y[i]) < h * h) {
                        EXPECT_TRUE(found.insert(j).second) << "particle listed twice";
                    }
            for (Index j = 0; j < s.size(); ++j)
                if (j != i && (x[j] - x[i]) * (x[j] - x[i]) + (y[j] - y[i]) * (y[j] - y[i]) < h * h)
                    brute.insert(j);
            ASSERT_EQ(found, brute) << "particle " << i;
        }
    }
}

TEST(CellList, SortGroupsParticlesByCellRank) {
    ParticleStore s = random_particles(800, 0.5, 0.5, 3);
    const CellGrid grid(0, 0, 0.5, 0.5, 0.05, CellOrder::Morton);
    CellList cl;
    cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y));
    Index prev = -1;
    for (Index i = 0; i < s.size(); ++i) {
        const Index r = grid.rank_of(s.data(RealField::X)[i], s.data(RealField::Y)[i]);
        EXPECT_GE(r, prev);
        EXPECT_EQ(r, cl.view().cell_of[i]);
        prev = r;
    }
    EXPECT_EQ(cl.cell_begin().back(), s.size());
}

TEST(CellList, SortIsStableAndPermutesEveryField) {
    ParticleStore s = random_particles(500, 0.3, 0.3, 5);
    for (Index i = 0; i < s.size(); ++i) {
        s.data(RealField::V)[i] = 10.0 * i;
        s.data(RealField::U)[i] = -1.0 * i;
    }
    const CellGrid grid(0, 0, 0.3, 0.3, 0.04, CellOrder::Morton);
    CellList cl;
    cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y));
    const std::int32_t* id = s.data(IntField::Id);
    for (Index i = 0; i < s.size(); ++i) {
        EXPECT_EQ(s.data(RealField::V)[i], 10.0 * id[i]);
        EXPECT_EQ(s.data(RealField::U)[i], -1.0 * id[i]);
        // Stable: inside a cell the original order (= id) is kept.
        if (i > 0 && cl.view().cell_of[i] == cl.view().cell_of[i - 1]) {
            EXPECT_GT(id[i], id[i - 1]);
        }
    }
}

TEST(CellList, ReportsParticlesOutsideTheGridAndLeavesStoreUnchanged) {
    ParticleStore s = random_particles(10, 1, 1, 1);
    s.data(RealField::X)[4] = 7.0;
    const CellGrid grid(0, 0, 1, 1, 0.1, CellOrder::Morton);
    CellList cl;
    const auto r = cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y));
    ASSERT_EQ(r.outside.size(), 1u);
    EXPECT_EQ(r.outside[0], 4);
    EXPECT_EQ(s.data(RealField::X)[4], 7.0);
}

TEST(CellGrid, RankOfRejectsNaNAndOutsideButKeepsTheSkyInTheTopRow) {
    const CellGrid grid(0, 0, 1, 1, 0.1, CellOrder::Morton);
    EXPECT_EQ(grid.rank_of(std::nan(""), 0.5), -1);
    EXPECT_EQ(grid.rank_of(0.5, std::nan("")), -1);
    EXPECT_EQ(grid.rank_of(-0.01, 0.5), -1);
    EXPECT_EQ(grid.rank_of(1.01, 0.5), -1);
    EXPECT_EQ(grid.rank_of(0.5, -0.01), -1);
    EXPECT_GE(grid.rank_of(0.5, 0.5), 0);
    EXPECT_EQ(grid.rank_of(0.55, 7.0), grid.rank_of(0.55, 0.95));  // open top
}

TEST(CellList, NeighboursAboveTheGridAreStillFound) {
    ParticleStore s;
    // Two close particles high above a grid of height 1 m, one far below them in the top row.
    s.append(Kind::Fluid, 0.50, 3.00, -1);
    s.append(Kind::Fluid, 0.53, 3.02, -1);
    s.append(Kind::Fluid, 0.51, 0.95, -1);
    const CellGrid grid(0, 0, 1, 1, 0.1, CellOrder::Morton);
    CellList cl;
    ASSERT_TRUE(
        cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y)).outside.empty());
    int close_pairs = 0;
    for (Index i = 0; i < 3; ++i)
        for (const IndexRange r : cl.view().stencil(i))
            for (Index j = r.begin; j < r.end; ++j) {
                const Real dx = s.data(RealField::X)[j] - s.data(RealField::X)[i];
                const Real dy = s.data(RealField::Y)[j] - s.data(RealField::Y)[i];
                close_pairs += (j != i && dx * dx + dy * dy < 0.01);
            }
    EXPECT_EQ(close_pairs, 2);  // the pair, seen from both sides
}

TEST(CellGrid, MortonRanksAreAPermutationInZOrder) {
    const CellGrid grid(0, 0, 0.4, 0.4, 0.1, CellOrder::Morton);  // 4 x 4 cells
    std::vector<Index> ranks;
    for (Index cy = 0; cy < 4; ++cy)
        for (Index cx = 0; cx < 4; ++cx)
            ranks.push_back(grid.rank_of(0.05 + 0.1 * cx, 0.05 + 0.1 * cy));
    const std::vector<Index> z{0, 1, 4, 5, 2, 3, 6, 7, 8, 9, 12, 13, 10, 11, 14, 15};
    EXPECT_EQ(ranks, z);
}

// The shares of the heavy passes: they cover every particle once, start on whole blocks, and
// give each thread the same cost although the fluid sits at one end of the sorted order.
TEST(CellList, SharesBalanceTheFluidAcrossThreadsOnWholeBlocks) {
    ParticleStore s;
    std::mt19937 rng(4);
    std::uniform_real_distribution<Real> ux(0, 1), uy(0, 1);
    for (Index i = 0; i < 4000; ++i) {
        const Real x = ux(rng), y = uy(rng);
        s.append(x < 0.3 ? Kind::Fluid : Kind::Wall, x, y, -1);  // the fluid: 30 % at the left
    }
    const CellGrid grid(0, 0, 1, 1, 0.04, CellOrder::Morton);
    const int nt = omp_get_max_threads();
    for (const int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        CellList cl;
        cl.sort_and_build(grid, s, s.data(RealField::X), s.data(RealField::Y));
        const CellListView v = cl.view();
        ASSERT_EQ(v.shares, threads);
        ASSERT_EQ(v.share_begin[0], 0);
        ASSERT_EQ(v.share_begin[threads], s.size());
        const std::int32_t* kind = s.data(IntField::Kind);
        double total = 0;
        for (Index i = 0; i < s.size(); ++i)
            total += kind[i] == kFluid ? 1.0 : 0.25;
        for (int t = 0; t < threads; ++t) {
            const Index b = v.share_begin[t], e = v.share_begin[t + 1];
            ASSERT_LE(b, e);
            if (t > 0) {
                EXPECT_EQ(b % kRangeAlignment, 0);
            }
            double cost = 0;
            for (Index i = b; i < e; ++i)
                cost += kind[i] == kFluid ? 1.0 : 0.25;
            // Within one block of fluid targets of the even share of the cost.
            EXPECT_NEAR(cost, total / threads, 2 * kRangeAlignment) << "thread " << t;
        }
    }
    omp_set_num_threads(nt);
}

TEST(CellList, ResultIsIndependentOfThreadCount) {
    ParticleStore a = random_particles(3000, 1, 1, 9), b = a;
    const CellGrid grid(0, 0, 1, 1, 0.03, CellOrder::Morton);
    CellList ca, cb;
    const int nt = omp_get_max_threads();
    omp_set_num_threads(1);
    ca.sort_and_build(grid, a, a.data(RealField::X), a.data(RealField::Y));
    omp_set_num_threads(std::max(2, nt));
    cb.sort_and_build(grid, b, b.data(RealField::X), b.data(RealField::Y));
    omp_set_num_threads(nt);
    for (Index i = 0; i < a.size(); ++i)
        ASSERT_EQ(a.data(IntField::Id)[i], b.data(IntField::Id)[i]);
}

}  // namespace wcmps
