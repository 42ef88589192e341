// SPDX-License-Identifier: MIT
#include "engine/scene/scene.hpp"

#include "engine/scene/dam_break_front.hpp"
#include "engine/scene/solids.hpp"
#include "engine/scene/walls.hpp"
#include "engine/scene/water.hpp"
#include "engine/stop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace wcmps {

int derived_wall_layers(Real re, Real l0, int requested) {
    if (requested > 0) return requested;
    // A fluid particle at l0/2 from the wall face sees to depth re - l0/2 behind it; layer k
    // (1-based) sits at (k - 1/2) l0 behind the face, so ceil(re/l0) layers cover the support.
    return std::max(4, static_cast<int>(std::ceil(re / l0 - 1e-9)));
}

namespace {
Index lattice_count(Real extent, Real l0) {
    return static_cast<Index>(std::llround(extent / l0));
}
}  // namespace

Real water_height(const CaseConfig& c) {
    Real h = 0;
    for (const WaterBlock& b : c.water)
        h = std::max(h, b.y_max - b.y_min);
    return h;
}

Real hydrostatic_row_height(Real eta, Real depth, Real a, Real gamma) {
    if (a <= 0) return eta;
    const Real k = 1 / gamma;
    const Real u0 = 1 + a * depth, u = 1 + a * (depth - eta);
    return (std::pow(u0, 1 - k) - std::pow(u, 1 - k)) / (a * (1 - k));
}

namespace {
/// The reservoir's depth H, the dam position x0 and a downstream layer's depth (wet bed).
void reservoir(const CaseConfig& c, SceneInfo& s) {
    // Tallest water column (the reservoir), the dam position x0 (its right face, or the gate)
    // and the depth of a downstream layer (wet bed) if a block starts at or beyond x0.
    const WaterBlock* tallest = &c.water.front();
    for (const WaterBlock& b : c.water)
        if (b.y_max - b.y_min > tallest->y_max - tallest->y_min) tallest = &b;
    s.water_height = tallest->y_max - tallest->y_min;
    s.dam_x = c.gate.enabled ? std::max(c.gate.x, tallest->x_max) : tallest->x_max;
    for (const WaterBlock& b : c.water)
        if (&b != tallest && b.x_min >= s.dam_x - 1e-9 && b.y_min <= 1e-12)
            s.downstream_depth = std::max(s.downstream_depth, b.y_max);
}

/// The modelled length of the channel (s.length, s.truncated, s.truncation_note).
void channel(const CaseConfig& c, Real re, SceneInfo& s) {
    const Real t_end = c.t_end;
    const Real l0 = c.spacing;
    // Model no more than the scene needs: no signal of the shallow-water dam break outruns its
    // front, the Ritter (1892) dry-bed front at 2 sqrt(g H) or the Stoker (1957) bore on a wet
    // bed. 20 % and 2 re of margin cover the non-hydrostatic start and the kernel support.
    s.length = c.tank.length;
    if (c.tank.truncate && !c.solids.empty()) {
        // The front's reach is that of a dam break on a flat bed; solids change the flow it
        // bounds (a sill holds it back, a slope speeds it up), so a scene with solids is
        // modelled whole.
        s.truncation_note =
            "tank.truncate is off: the scene has solids, and the dam-break "
            "front that sets the cut does not know them";
        return;
    }
    if (c.tank.truncate) {
        const DamBreakFront front = dam_break_front(
            s.water_height, std::min(s.downstream_depth, 0.999 * s.water_height), c.g);
        const Real speed = front.speed;
        const Real reach = s.dam_x + 1.2 * speed * t_end + 2 * re;
        const Real cut = std::ceil(reach / l0) * l0;
        if (cut < c.tank.length) {
            s.length = cut;
            s.truncated = true;
            std::ostringstream os;
            os << "channel truncated from " << c.tank.length << " m to " << cut << " m: the "
               << (front.wet ? "bore (Stoker" : "front (Ritter") << ", " << speed
               << " m/s, with 20 % margin) cannot pass x = " << reach << " m before t = " << t_end
               << " s";
            s.truncation_note = os.str();
        }
    }
}
}  // namespace

SceneInfo scene_extent(const CaseConfig& c, Real re) {
    SceneInfo s;
    s.wall_layers = derived_wall_layers(re, c.spacing, c.walls.layers);
    reservoir(c, s);
    channel(c, re, s);
    return s;
}

namespace {
/// Collects the particles of the scene, counts them in its totals, and writes them into the
/// store at once (one allocation and one pass per field: appending 10^6 particles one by one
/// to the store's 40 arrays took most of the set-up).
struct Placer {
    SceneInfo& s;
    struct Staged {
        Real x, y, nx, ny;
        Kind kind;
        std::int32_t body;
    };
    std::vector<Staged> all;
    void add(Kind k, Real x, Real y, std::int32_t body, Real nx = 0, Real ny = 0) {
        all.push_back({x, y, nx, ny, k, body});
        if (k == Kind::Fluid) ++s.n_fluid;
        if (k == Kind::Wall) ++s.n_wall;
        if (k == Kind::Dummy) ++s.n_dummy;
        if (body == scene::kGateBody) ++s.n_gate;
    }
    /// The store holds the particles in the order they were added, their Id their index.
    void write(ParticleStore& store) const {
        store.resize(0);
        store.resize(static_cast<Index>(all.size()));
        Real* x = store.data(RealField::X);
        Real* y = store.data(RealField::Y);
        Real* nx = store.data(RealField::WallNx);
        Real* ny = store.data(RealField::WallNy);
        std::int32_t* kind = store.data(IntField::Kind);
        std::int32_t* id = store.data(IntField::Id);
        std::int32_t* body = store.data(IntField::Body);
        for (std::size_t k = 0; k < all.size(); ++k) {
            const Staged& q = all[k];
            x[k] = q.x;
            y[k] = q.y;
            nx[k] = q.nx;
            ny[k] = q.ny;
            kind[k] = static_cast<std::int32_t>(q.kind);
            id[k] = static_cast<std::int32_t>(k);
            body[k] = q.body;
        }
    }
};

/// Gate footprint: [gate.x, gate.x + layers l0] x [0, gate.height].
struct GateFootprint {
    bool enabled;
    Real x0, x1, height;
    bool contains(Real x, Real y) const { return enabled && x > x0 && x < x1 && y < height; }
};

GateFootprint gate_footprint(const CaseConfig& c, int layers) {
    return {c.gate.enabled, c.gate.x, c.gate.x + layers * c.spacing, c.gate.height};
}

/// The lattice a water body is placed on: a box's own, from its lower left corner (round(extent
/// / l0) columns and rows, so that its area is n l0^2), the tank's for a polygon or a fill.
struct BodyLattice {
    Real x0, y0;   ///< origin [m]: nodes at (x0 + (i + 1/2) l0, y0 + (j + 1/2) l0)
    Index i0, j0;  ///< first column and row
    Index nx, ny;  ///< columns and rows
};

BodyLattice lattice_of(const WaterBlock& b, Real L, Real l0) {
    if (b.shape == WaterShape::Box)
        return {b.x_min,
                b.y_min,
                0,
                0,
                lattice_count(std::min(b.x_max, L) - b.x_min, l0),
                lattice_count(b.y_max - b.y_min, l0)};
    const auto lo = [l0](Real v) { return static_cast<Index>(std::floor(v / l0)); };
    const auto hi = [l0](Real v) { return static_cast<Index>(std::ceil(v / l0)); };
    return {0,
            0,
            lo(b.x_min),
            lo(b.y_min),
            hi(std::min(b.x_max, L)) - lo(b.x_min),
            hi(b.y_max) - lo(b.y_min)};
}

/// The water bodies, cut at the modelled length L, around the gate and around the solids.
void place_water(const CaseConfig& c, Real L, Real stiffness, Real kappa, const GateFootprint& gate,
                 const scene::WaterClearance& clear, Placer& p) {
    const Real l0 = c.spacing;
    const Real a = c.hydrostatic_init ? c.rho0 * c.g / stiffness : Real(0);
    for (const WaterBlock& b : c.water) {
        const BodyLattice lat = lattice_of(b, L, l0);
        const scene::Region region =
            b.shape == WaterShape::Box ? scene::Region{} : scene::water_region(b);
        const scene::RowCover inside(region, -l0, L + l0, 0);
        // Which lattice points are water (method.md §7.3), on the uncompressed lattice: those of
        // the body, before the modelled length, outside the gate and the bodies named before
        // (a box's points compressed for its whole depth, as before scenes), and clear of every
        // solid.
        std::vector<std::uint8_t> water(static_cast<std::size_t>(lat.nx) * lat.ny, 0);
        long long clipped = 0;
        for (Index j = 0; j < lat.ny; ++j) {
            poll_stop("the set-up (scene)");  // a large scene takes seconds to build
            const Real eta = (j + lat.j0 + Real(0.5)) * l0;
            const Real y = lat.y0 + eta;
            const Real yc =
                lat.y0 + hydrostatic_row_height(eta, b.y_max - b.y_min, a, kappa * c.gamma);
            for (Index i = 0; i < lat.nx; ++i) {
                const Real x = lat.x0 + (i + lat.i0 + Real(0.5)) * l0;
                if (x >= L) continue;
                if (b.shape == WaterShape::Box) {
                    if (gate.contains(x, yc)) continue;
                    bool dup = false;
                    for (const WaterBlock& prev : c.water) {
                        if (&prev == &b) break;
                        dup = dup || (prev.shape == WaterShape::Box && x > prev.x_min &&
                                      x < prev.x_max && yc > prev.y_min && yc < prev.y_max);
                    }
                    if (dup) continue;
                } else if (!inside.covers(scene::Point(x, y))) {
                    continue;
                }
                if (!clear.allows(x, y)) {
                    ++clipped;
                    continue;
                }
                water[static_cast<std::size_t>(j) * lat.nx + i] = 1;
            }
        }
        // Each vertical run of water points is compressed for the depth below the body's
        // surface from the run's bottom up (method.md §7.3): a column on the floor as before
        // scenes, one over a solid from the solid's face.
        std::vector<Real> yc(water.size(), 0);
        for (Index i = 0; i < lat.nx; ++i) {
            const Real x = lat.x0 + (i + lat.i0 + Real(0.5)) * l0;
            const Real top = scene::water_surface(b, x);
            Index start = 0;
            for (Index j = 0; j < lat.ny; ++j) {
                const std::size_t k = static_cast<std::size_t>(j) * lat.nx + i;
                if (!water[k]) continue;
                if (j == 0 || !water[k - lat.nx]) start = j;
                const Real bottom = lat.y0 + (start + lat.j0) * l0;
                yc[k] = bottom + hydrostatic_row_height((j - start + Real(0.5)) * l0, top - bottom,
                                                        a, kappa * c.gamma);
            }
        }
        for (Index j = 0; j < lat.ny; ++j)
            for (Index i = 0; i < lat.nx; ++i) {
                const std::size_t k = static_cast<std::size_t>(j) * lat.nx + i;
                if (water[k]) p.add(Kind::Fluid, lat.x0 + (i + lat.i0 + Real(0.5)) * l0, yc[k], -1);
            }
        if (clipped > 0)
            p.s.notes.push_back("water." + b.name + ": " + std::to_string(clipped) +
                                " lattice points inside a solid or closer than l0/2 to one left "
                                "out");
    }
}

/// The wall and dummy particles of every body, with their outward normals.
void place_walls(const std::vector<scene::WallNode>& nodes, Placer& p) {
    for (const scene::WallNode& n : nodes)
        p.add(n.wall ? Kind::Wall : Kind::Dummy, n.x, n.y, n.body, n.nx, n.ny);
}

/// Parent of every particle: for a dummy the Id of its wall-layer particle, -1 for the others.
void set_dummy_parents(ParticleStore& store, Real l0, int layers) {
    // Parent of each dummy: the nearest wall-layer particle of the same body, found on a
    // hash grid of cell l0 (a dummy lies at most `layers` spacings from its parent).
    const Index n = store.size();
    const Real* x = store.data(RealField::X);
    const Real* y = store.data(RealField::Y);
    const std::int32_t* kind = store.data(IntField::Kind);
    const std::int32_t* body = store.data(IntField::Body);
    std::int32_t* parent = store.data(IntField::Parent);
    std::unordered_map<long long, std::vector<Index>> walls;
    auto key = [&](long long cx, long long cy) { return cx * 4000037LL + cy; };
    for (Index i = 0; i < n; ++i) {
        parent[i] = -1;
        if (kind[i] == kWall)
            walls[key(std::llround(std::floor(x[i] / l0)), std::llround(std::floor(y[i] / l0)))]
                .push_back(i);
    }
    for (Index i = 0; i < n; ++i) {
        if (kind[i] != kDummy) continue;
        const long long cx = std::llround(std::floor(x[i] / l0));
        const long long cy = std::llround(std::floor(y[i] / l0));
        Real best = std::numeric_limits<Real>::infinity();
        Index arg = -1;
        for (long long a = -layers - 1; a <= layers + 1; ++a)
            for (long long b = -layers - 1; b <= layers + 1; ++b) {
                auto it = walls.find(key(cx + a, cy + b));
                if (it == walls.end()) continue;
                for (const Index j : it->second) {
                    if (body[j] != body[i]) continue;
                    const Real d2 = (x[j] - x[i]) * (x[j] - x[i]) + (y[j] - y[i]) * (y[j] - y[i]);
                    if (d2 < best - 1e-12 * l0 * l0) {
                        best = d2;
                        arg = j;
                    }
                }
            }
        if (arg < 0) throw std::logic_error("build_scene: a dummy particle has no wall parent");
        parent[i] = store.data(IntField::Id)[arg];
    }
}

/// The grid box (s.grid_*) and the box a particle may not leave (s.x_lo .. s.y_hi).
void set_boxes(const CaseConfig& c, Real re, SceneInfo& s) {
    const Real l0 = c.spacing;
    const Real L = s.length;
    const Real H = c.tank.height;
    const bool right_wall = c.tank.right == EndKind::Wall;
    // Grid box: walls plus one cell of margin; the ceiling at twice the wall height (and at
    // least 1 m above the water) leaves room for jets and splashes. The gate may rise into it.
    const Real t = s.wall_layers * l0;
    const Real margin = re;
    s.grid_x0 = -t - margin;
    s.grid_x1 = L + t + margin;
    s.grid_y0 = -t - margin;
    s.grid_y1 = H + margin;
    s.x_lo = -Real(0.5) * l0;
    s.x_hi = right_wall ? L + Real(0.5) * l0 : L;  // an outflow removes water past x = L
    s.y_lo = -Real(0.5) * l0;
    s.y_hi = H + t;
}
}  // namespace

SceneInfo build_scene(const CaseConfig& c, Real re, Real stiffness, Real kappa,
                      ParticleStore& store) {
    SceneInfo s = scene_extent(c, re);
    const Real l0 = c.spacing;
    const GateFootprint gate = gate_footprint(c, s.wall_layers);
    const scene::SceneFrame frame = scene::scene_frame(c, s.length, s.wall_layers);
    const std::vector<scene::Body> bodies = scene::scene_bodies(c, frame);
    const std::vector<scene::WetSegment> wet = scene::wetted_boundary(bodies, frame);
    std::vector<scene::WallNode> walls = scene::wall_nodes(bodies, wet, frame, s.wall_layers);
    scene::share_faces(walls, wet, l0);
    Index lattice = 0;  // the water blocks' lattice points, an upper bound of the fluid
    for (const WaterBlock& b : c.water)
        lattice += lattice_count(std::min(b.x_max, s.length) - b.x_min, l0) *
                   lattice_count(b.y_max - b.y_min, l0);
    Placer p{s, {}};
    p.all.reserve(static_cast<std::size_t>(lattice) + walls.size());
    place_water(c, s.length, stiffness, kappa, gate, scene::WaterClearance(bodies, frame), p);
    s.fluid_area = s.n_fluid * l0 * l0;
    place_walls(walls, p);
    p.write(store);
    set_dummy_parents(store, l0, s.wall_layers);
    set_boxes(c, re, s);
    for (const scene::Body& b : bodies) {
        const scene::Point m = scene::centroid(b.region);
        std::array<Real, 2> about{m.x(), m.y()};
        for (const SolidConfig& sc : c.solids)
            if (sc.name == b.name && sc.moment_about) about = *sc.moment_about;
        s.bodies.push_back({b.name, b.id, b.moving, about});
    }
    // The faces of the wall layer, by Id (the walls follow the fluid in the store).
    const auto first_wall = static_cast<std::int32_t>(s.n_fluid);
    for (std::size_t k = 0; k < walls.size(); ++k)
        if (walls[k].wall)
            s.faces.push_back({first_wall + static_cast<std::int32_t>(k), walls[k].body,
                               walls[k].face_length, walls[k].face_dx, walls[k].face_dy,
                               walls[k].nx, walls[k].ny});
    return s;
}

}  // namespace wcmps
