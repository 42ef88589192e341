// SPDX-License-Identifier: MIT
#include "kernels/number_density.hpp"

#include "kernels/lattice.hpp"
#include "kernels/weight.hpp"
#include "tests/support/lattice.hpp"

#include <gtest/gtest.h>

namespace wcmps::kernels {

TEST(NumberDensity, InteriorOfTheLatticeIsN0) {
    const Real l0 = 0.01;
    test::Lattice lat(30, 30, l0, 4.2 * l0);
    const CubicWeight w(4 * l0);
    std::vector<Real> n(static_cast<std::size_t>(lat.size()));
    number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, n.data());
    const Real n0 = square_lattice_constants(w, l0).n0;
    const auto in = lat.interior(4 * l0);
    ASSERT_FALSE(in.empty());
    for (const Index i : in)
        EXPECT_NEAR(n[static_cast<std::size_t>(i)], n0, 1e-12);
}

TEST(NumberDensity, CornerHasAQuarterSupportAndEdgesHalf) {
    // A corner particle of a large lattice sees one quadrant (plus the two half-axes).
    const Real l0 = 1.0;
    test::Lattice lat(20, 20, l0, 4.2);
    const CubicWeight w(4.0);
    std::vector<Real> n(static_cast<std::size_t>(lat.size()));
    number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, n.data());
    Real quadrant = 0, axis = 0;
    for (int a = 1; a < 4; ++a)
        axis += w.of_r(a);
    for (int a = 1; a < 4; ++a)
        for (int b = 1; b < 4; ++b)
            quadrant += w.masked(a * a + b * b);
    for (Index i = 0; i < lat.size(); ++i) {
        if (lat.x()[i] == 0 && lat.y()[i] == 0) {
            EXPECT_NEAR(n[static_cast<std::size_t>(i)], quadrant + 2 * axis, 1e-12);
        }
    }
    const Real n0 = square_lattice_constants(w, l0).n0;
    EXPECT_NEAR(4 * quadrant + 4 * axis, n0, 1e-12);
}

TEST(NumberDensity, OfKindSkipsOtherTargets) {
    test::Lattice lat(10, 10, 1.0, 4.2);
    std::int32_t* kind = lat.store.data(IntField::Kind);
    for (Index i = 0; i < lat.size(); i += 2)
        kind[i] = kWall;
    std::vector<Real> a(static_cast<std::size_t>(lat.size())), b(a.size());
    const CubicWeight w(4.0);
    number_density(lat.size(), lat.x(), lat.y(), lat.cells.view(), w, a.data());
    number_density_of_kind(lat.size(), lat.x(), lat.y(), kind, kFluid, lat.cells.view(), w,
                           b.data());
    for (Index i = 0; i < lat.size(); ++i)
        EXPECT_EQ(b[static_cast<std::size_t>(i)],
                  kind[i] == kFluid ? a[static_cast<std::size_t>(i)] : 0.0);
}

}  // namespace wcmps::kernels
