// SPDX-License-Identifier: MIT
/// \file
/// \brief Lattice reference values n0 and lambda (method.md §0): computed numerically on the
/// initial square lattice, never from the continuum integral.
///
///   n0     = sum_{j != i} w(|r_ij|)                 over the lattice points within re
///   lambda = sum_{j != i} |r_ij|^2 w(|r_ij|) / n0   (Koshizuka & Oka 1996)          [m^2]
#pragma once

#include "engine/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace wcmps::kernels {

struct LatticeConstants {
    Real n0;         ///< number density of an interior particle [1]
    Real lambda;     ///< Laplacian correction [m^2]
    int neighbours;  ///< lattice points within re (excluding the particle itself)
};

template <class Weight>
LatticeConstants square_lattice_constants(const Weight& w, Real l0) {
    const int m = static_cast<int>(std::ceil(w.re / l0)) + 1;
    Real n0 = 0, s2 = 0;
    int count = 0;
    for (int a = -m; a <= m; ++a)
        for (int b = -m; b <= m; ++b) {
            const Real dx = a * l0, dy = b * l0;
            const Real r2 = dx * dx + dy * dy;
            const Real wij = w.masked(r2);
            n0 += wij;
            s2 += r2 * wij;
            count += (r2 > 0 && r2 < w.re2) ? 1 : 0;
        }
    return {n0, s2 / n0, count};
}

/// The worst lattice mode of the explicit PND diffusion (method.md §4.2): the largest
///   S(k) = sum_{j != i} w(|r_ij|) (1 - cos(k . r_ij)) / n0
/// over the wave vectors k of the square lattice, sampled on (samples + 1)^2 points of
/// [0, pi/l0]^2 (S is even in kx and ky on the square lattice, which holds (a, b) with all four
/// signs). A mode e^{i k.r} of the PND changes by the factor 1 - W S(k) in one explicit step of
/// the diffusion, W = delta C 2d l0^2 / lambda, so the step is stable for W S_max <= 2.
/// S_max = 1.164 for the cubic kernel at re = 4 l0, at the checkerboard k = (pi, pi)/l0.  [1]
template <class Weight>
Real diffusion_worst_mode(const Weight& w, Real l0, int samples = 64) {
    struct Point {
        int a, b;
        Real w;
    };
    std::vector<Point> support;  // the lattice points with w > 0 (48 at re = 4 l0)
    const int m = static_cast<int>(std::ceil(w.re / l0)) + 1;
    Real n0 = 0;
    for (int a = -m; a <= m; ++a)
        for (int b = -m; b <= m; ++b) {
            const Real wij = w.masked(Real(a * a + b * b) * l0 * l0);
            if (wij > 0) support.push_back({a, b, wij});
            n0 += wij;
        }
    const Real pi = std::acos(Real(-1));
    Real worst = 0;
    for (int p = 0; p <= samples; ++p)
        for (int q = 0; q <= samples; ++q) {
            const Real kx = pi * p / samples, ky = pi * q / samples;  // times 1/l0
            Real s = 0;
            for (const Point& j : support)
                s += j.w * (1 - std::cos(kx * j.a + ky * j.b));
            worst = std::max(worst, s / n0);
        }
    return worst;
}

/// Number density of an interior particle of a lattice with spacing l0 in x and s l0 in y.
template <class Weight>
Real stretched_lattice_density(const Weight& w, Real l0, Real s) {
    const int mx = static_cast<int>(std::ceil(w.re / l0)) + 1;
    const int my = static_cast<int>(std::ceil(w.re / (s * l0))) + 1;
    Real n = 0;
    for (int a = -mx; a <= mx; ++a)
        for (int b = -my; b <= my; ++b) {
            const Real dx = a * l0, dy = b * s * l0;
            n += w.masked(dx * dx + dy * dy);
        }
    return n;
}

/// kappa = -d ln n / d ln s at s = 1: how the discrete number density responds to a vertical
/// compression of the lattice (1 for a continuum; 1.18 for the cubic kernel at re = 4 l0).
template <class Weight>
Real lattice_compression_exponent(const Weight& w, Real l0) {
    const Real e = 1e-4;
    const Real np = stretched_lattice_density(w, l0, 1 + e);
    const Real nm = stretched_lattice_density(w, l0, 1 - e);
    return -(std::log(np) - std::log(nm)) / (std::log1p(e) - std::log1p(-e));
}

}  // namespace wcmps::kernels
