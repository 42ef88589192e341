// SPDX-License-Identifier: MIT
#include "kernels/lattice.hpp"

#include "kernels/weight.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace wcmps::kernels {

// method.md §0, lattice reference values (square lattice, 2-D), 4 significant digits.
struct Row {
    bool cubic;
    double re, n0, lambda_l02, lambda_re2;
};

// Printed by ctest in the test's name line instead of the raw bytes of the struct.
void PrintTo(const Row& r, std::ostream* os) {
    *os << (r.cubic ? "cubic" : "Koshizuka") << " re = " << r.re << " l0";
}

class LatticeTable : public ::testing::TestWithParam<Row> {};

TEST_P(LatticeTable, MatchesMethodTable) {
    const Row r = GetParam();
    const Real l0 = 0.01;
    const LatticeConstants c = r.cubic ? square_lattice_constants(CubicWeight(r.re * l0), l0)
                                       : square_lattice_constants(KoshizukaWeight(r.re * l0), l0);
    EXPECT_NEAR(c.n0, r.n0, 5e-5);
    EXPECT_NEAR(c.lambda / (l0 * l0), r.lambda_l02, 5e-5);
    EXPECT_NEAR(c.lambda / (r.re * r.re * l0 * l0), r.lambda_re2, 5e-5);
}

INSTANTIATE_TEST_SUITE_P(Method, LatticeTable,
                         ::testing::Values(Row{true, 2.1, 0.7146, 1.1967, 0.2714},
                                           Row{true, 3.1, 2.2414, 1.8441, 0.1919},
                                           Row{true, 4.0, 4.1983, 2.7345, 0.1709},
                                           Row{false, 2.1, 6.5397, 1.3884, 0.3148},
                                           Row{false, 3.1, 18.9764, 2.4485, 0.2548},
                                           Row{false, 4.0, 35.6092, 3.7071, 0.2317}),
                         [](const ::testing::TestParamInfo<Row>& param_info) {
                             const Row& r = param_info.param;
                             return std::string(r.cubic ? "Cubic" : "Koshizuka") + "_re" +
                                    std::to_string(static_cast<int>(r.re * 10)) + "tenths_l0";
                         });

TEST(Lattice, WorstModeOfTheExplicitDiffusion) {
    // S_max = max_k sum_j w_j (1 - cos k.r_j) / n0 (kernels::diffusion_worst_mode). An
    // independent evaluation (numpy, 401 x 401 wave vectors over [-pi, pi]^2) gives 1.164149 at
    // the checkerboard k = (pi, pi)/l0 for the cubic kernel at re = 4 l0; there every pair term
    // is w_j (1 - (-1)^(a+b)), i.e. 2 w_j for odd a + b. The loader's rule: W S_max <= 1.6.
    const Real l0 = 0.01;
    const CubicWeight w(4 * l0);
    const Real worst = diffusion_worst_mode(w, l0);
    EXPECT_NEAR(worst, 1.164149, 5e-6);
    Real odd = 0, n0 = 0;
    for (int a = -5; a <= 5; ++a)
        for (int b = -5; b <= 5; ++b) {
            const Real wij = w.masked(Real(a * a + b * b) * l0 * l0);
            n0 += wij;
            if ((a + b) % 2 != 0) odd += 2 * wij;
        }
    EXPECT_NEAR(worst, odd / n0, 1e-12);
    // Below 2, the value of a mode with every neighbour in antiphase (the loader's earlier rule
    // W <= 1 assumed it): the checkerboard leaves the neighbours with even a + b in phase.
    EXPECT_LT(worst, 2.0);
}

TEST(Lattice, NeighbourCountsOfTheSquareLattice) {
    // Lattice points with 0 < |(a, b)| < 4: 48 in all; r = 4 exactly carries w = 0 and is not
    // counted.
    const auto c = square_lattice_constants(CubicWeight(4.0), 1.0);
    EXPECT_EQ(c.neighbours, 44);
    const auto c21 = square_lattice_constants(CubicWeight(2.1), 1.0);
    EXPECT_EQ(c21.neighbours, 12);
}

TEST(Lattice, ConstantsScaleWithSpacing) {
    // n0 is dimensionless and lambda scales with l0^2.
    const auto a = square_lattice_constants(CubicWeight(0.04), 0.01);
    const auto b = square_lattice_constants(CubicWeight(4e-4), 1e-4);
    EXPECT_NEAR(a.n0, b.n0, 1e-12);
    EXPECT_NEAR(a.lambda / 1e-4, b.lambda / 1e-8, 1e-10);
}

TEST(Lattice, CompressionExponentOfTheCubicKernel) {
    // n ~ s^-kappa under a vertical stretch s; the continuum value is 1. Computed by finite
    // differences of the lattice sum, cross-checked independently (numpy) at 1.1793.
    EXPECT_NEAR(lattice_compression_exponent(CubicWeight(4.0), 1.0), 1.1793, 1e-3);
    EXPECT_NEAR(stretched_lattice_density(CubicWeight(4.0), 1.0, 1.0), 4.1983, 5e-5);
}

TEST(Weight, CubicKernelShape) {
    const CubicWeight w(2.0);
    EXPECT_DOUBLE_EQ(w.of_r(0), 1.0);
    EXPECT_DOUBLE_EQ(w.of_r(1.0), 0.125);
    EXPECT_DOUBLE_EQ(w.of_r(2.0), 0.0);
    EXPECT_DOUBLE_EQ(w.masked(0.0), 0.0);  // self excluded
    EXPECT_DOUBLE_EQ(w.masked(1.0), 0.125);
    EXPECT_DOUBLE_EQ(w.masked(4.0), 0.0);  // r = re
    EXPECT_DOUBLE_EQ(w.masked(9.0), 0.0);
    for (double r = 0.05; r < 2.0; r += 0.05)
        EXPECT_GT(w.of_r(r - 0.05), w.of_r(r));
}

TEST(Weight, KoshizukaKernelShape) {
    const KoshizukaWeight w(2.0);
    EXPECT_DOUBLE_EQ(w.masked(1.0), 1.0);
    EXPECT_DOUBLE_EQ(w.masked(4.0), 0.0);
    EXPECT_DOUBLE_EQ(w.masked(0.0), 0.0);
}

}  // namespace wcmps::kernels
