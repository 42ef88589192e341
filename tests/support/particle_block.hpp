// SPDX-License-Identifier: MIT
/// \file
/// \brief Test support: a rectangular lattice block of fluid framed by wall-layer and dummy
/// rings (a closed box, or a tank open at the top), sorted by cell rank with its cell list.
#pragma once

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace wcmps::test {

struct ParticleBlock {
    Real l0;
    ParticleStore store;
    CellGrid grid;
    CellList cells;

    /// nx x ny lattice points of spacing l0 (x = (a - nx/2) l0, y = b l0, integer a, b, so that
    /// with l0 a power of two every coordinate and every squared distance is exact). Ring k from
    /// the outside (k = min distance in lattice steps to the left, right, bottom and, unless
    /// `open_top`, top edge): k < n_dummy dummy, k < n_dummy + n_wall wall layer, else fluid.
    /// `jitter` moves every particle by up to jitter l0 (fixed seed).
    ParticleBlock(Index nx, Index ny, Real spacing, int n_dummy, int n_wall, Real cell,
                  bool open_top = false, Real jitter = 0, unsigned seed = 11)
        : l0(spacing) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<Real> d(-jitter * l0, jitter * l0);
        for (Index b = 0; b < ny; ++b)
            for (Index a = 0; a < nx; ++a) {
                Index k = std::min({a, nx - 1 - a, b});
                if (!open_top) k = std::min(k, ny - 1 - b);
                const Kind kind = k < n_dummy            ? Kind::Dummy
                                  : k < n_dummy + n_wall ? Kind::Wall
                                                         : Kind::Fluid;
                Real x = (a - nx / 2) * l0, y = b * l0;
                if (jitter > 0) {
                    x += d(rng);
                    y += d(rng);
                }
                store.append(kind, x, y, kind == Kind::Fluid ? -1 : 0);
            }
        const Real x0 = (-nx / 2 - 2) * l0 - cell, x1 = (nx - nx / 2 + 2) * l0 + cell;
        grid = CellGrid(x0, -2 * l0 - cell, x1, (ny + 2) * l0 + cell, cell, CellOrder::Morton);
        cells.sort_and_build(grid, store, store.data(RealField::X), store.data(RealField::Y), true);
    }

    Index size() const { return store.size(); }
    const Real* x() const { return store.data(RealField::X); }
    const Real* y() const { return store.data(RealField::Y); }
    const std::int32_t* kind() const { return store.data(IntField::Kind); }
    std::size_t n() const { return static_cast<std::size_t>(size()); }

    /// Distance from particle i to the nearest dummy particle [m] (brute force).
    Real distance_to_dummy(Index i) const {
        Real best = 1e300;
        for (Index j = 0; j < size(); ++j)
            if (kind()[j] == kDummy) {
                const Real dx = x()[j] - x()[i], dy = y()[j] - y()[i];
                best = std::min(best, dx * dx + dy * dy);
            }
        return std::sqrt(best);
    }
};

}  // namespace wcmps::test
