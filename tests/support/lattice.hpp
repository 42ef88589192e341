// SPDX-License-Identifier: MIT
/// \file
/// \brief Test support: square lattices of particles with their cell list, and brute-force
/// reference sums.
#pragma once

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace wcmps::test {

/// nx x ny fluid particles on a square lattice of spacing l0, (optionally jittered by
/// `jitter` l0 with a fixed seed), sorted by Morton cell rank with a cell size `cell`.
struct Lattice {
    Index nx, ny;
    Real l0;
    ParticleStore store;
    CellGrid grid;
    CellList cells;

    Lattice(Index nx_, Index ny_, Real l0_, Real cell, Real jitter = 0, unsigned seed = 7)
        : nx(nx_), ny(ny_), l0(l0_) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<Real> u(-jitter * l0, jitter * l0);
        for (Index j = 0; j < ny; ++j)
            for (Index i = 0; i < nx; ++i)
                store.append(Kind::Fluid, i * l0 + u(rng), j * l0 + u(rng), -1);
        grid = CellGrid(-2 * l0 - cell, -2 * l0 - cell, nx * l0 + cell, ny * l0 + cell, cell,
                        CellOrder::Morton);
        sort();
    }
    void sort() {
        cells.sort_and_build(grid, store, store.data(RealField::X), store.data(RealField::Y), true);
    }
    Index size() const { return store.size(); }
    const Real* x() const { return store.data(RealField::X); }
    const Real* y() const { return store.data(RealField::Y); }
    /// Bottom layers as walls: particles below y = dummy_below become dummies, those below
    /// y = wall_below wall-layer particles, the rest stay fluid.
    void set_bottom_layers(Real dummy_below, Real wall_below) {
        std::int32_t* kind = store.data(IntField::Kind);
        for (Index i = 0; i < size(); ++i)
            kind[i] = y()[i] < dummy_below ? kDummy : (y()[i] < wall_below ? kWall : kFluid);
    }
    /// Particles at least `margin` from every edge of the lattice.
    std::vector<Index> interior(Real margin) const {
        std::vector<Index> out;
        for (Index i = 0; i < size(); ++i)
            if (x()[i] >= margin && x()[i] <= (nx - 1) * l0 - margin && y()[i] >= margin &&
                y()[i] <= (ny - 1) * l0 - margin)
                out.push_back(i);
        return out;
    }
    std::vector<Real> sample(const std::function<Real(Real, Real)>& f) const {
        std::vector<Real> v(static_cast<std::size_t>(size()));
        for (Index i = 0; i < size(); ++i)
            v[static_cast<std::size_t>(i)] = f(x()[i], y()[i]);
        return v;
    }
};

}  // namespace wcmps::test
