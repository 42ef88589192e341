// SPDX-License-Identifier: MIT
/// \file
/// \brief Where water may start in a scene (docs/method.md §7.3): a lattice point of a water
/// body is water when it lies outside every body and at least l0/2 from every body's outline,
/// so that it keeps the lattice's distance from the wall layer that lies l0/2 behind a face.
#pragma once

#include "engine/scene/solids.hpp"

#include <vector>

namespace wcmps::scene {

class WaterClearance {
  public:
    WaterClearance(const std::vector<Body>& bodies, const SceneFrame& f);
    /// Whether water may start at (x, y) [m]: outside every body and at least l0/2 (less
    /// 1e-6 l0 of round-off) from every outline.
    bool allows(Real x, Real y) const;

  private:
    using Box = bg::model::box<Point>;
    std::vector<Segment> outline_;
    boost::geometry::index::rtree<std::pair<Box, std::size_t>,
                                  boost::geometry::index::quadratic<16>>
        tree_;
    std::vector<RowCover> covers_;
    Real clearance_;
};

}  // namespace wcmps::scene
