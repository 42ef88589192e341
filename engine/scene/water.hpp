// SPDX-License-Identifier: MIT
/// \file
/// \brief Where water may start in a scene (docs/method.md §7.3): a lattice point of a water
/// body is water when it lies outside every body and at least l0/2 from every body's outline,
/// so that it keeps the lattice's distance from the wall layer that lies l0/2 behind a face.
#pragma once

#include "engine/scene/solids.hpp"

#include <vector>

namespace wcmps::scene {

/// The region of a polygon or fill water body as the loader drew it (WaterBlock::region).
Region water_region(const WaterBlock& b);

/// The rings of a region, for WaterBlock::region (each outer ring followed by its holes).
std::vector<WaterRing> rings_of(const Region& r);

/// Everything below `level` in the tank's inner box [0, L] x [0, level] that is connected to
/// `seed` around the bodies (a reservoir behind a dam, a pool behind a sill). GeometryError:
/// the seed lies at or above the level, inside a body (named), or on an outline.
Region fill_region(const std::vector<Body>& bodies, const SceneFrame& f, Point2 seed, Real level);

/// The height of the water surface above x [m]: a box's top, a fill's level, the top of a
/// polygon's region on the vertical through x (its lowest y if the vertical misses it).
Real water_surface(const WaterBlock& b, Real x);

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
