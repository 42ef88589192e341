// SPDX-License-Identifier: MIT
/// \file
/// \brief Test support: the wall-pressure sensor before the interpolated ones
/// (engine/analysis/probes.cpp), kept for the tests that compare with it: the plain mean of the
/// wall-layer particles (tank body) whose centre lies within |y_j - y| <= d/2 [Pa], 0 Pa when none
/// does (a face shorter than l0 often holds none).
#pragma once

#include "engine/analysis/probes.hpp"
#include "engine/particle_store.hpp"

#include <cmath>

namespace wcmps::test {

inline Real probe_wall_layer_mean(const ParticleStore& s, WallSide wall, Real length, Real yc,
                                  Real d, Real l0) {
    const Real* x = s.data(RealField::X);
    const Real* y = s.data(RealField::Y);
    const Real* p = s.data(RealField::P);
    const std::int32_t* kind = s.data(IntField::Kind);
    const std::int32_t* body = s.data(IntField::Body);
    const Real wall_x = wall == WallSide::Left ? -Real(0.5) * l0 : length + Real(0.5) * l0;
    Real sum = 0;
    int count = 0;
    for (Index i = 0; i < s.size(); ++i)
        if (std::abs(y[i] - yc) <= Real(0.5) * d && kind[i] == kWall && body[i] == 0 &&
            std::abs(x[i] - wall_x) < Real(0.25) * l0) {
            sum += p[i];
            ++count;
        }
    return count > 0 ? sum / count : Real(0);
}

}  // namespace wcmps::test
