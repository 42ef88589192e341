// SPDX-License-Identifier: MIT
// What a run takes, estimated before anything is allocated (engine/driver/resources.hpp), and the
// refusal of runs that cannot fit or cannot end, naming the key that drives the figure.
#include "engine/driver/resources.hpp"

#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"
#include "engine/simulation.hpp"
#include "tests/support/cases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sched.h>
#include <string>
#include <vector>

namespace wcmps {

namespace {
CaseConfig zhou(std::vector<std::string> sets = {}) {
    return load_case_file(test::zhou_case_path(), sets);
}

/// The message of the refusal of `c` with the limits `l`, or "" if it is accepted.
std::string refusal(const CaseConfig& c, ResourceLimits l) {
    try {
        check_resources(c, estimate_resources(c), l);
    } catch (const CaseError& e) {
        return e.what();
    }
    return "";
}

ResourceLimits roomy() {
    ResourceLimits l;
    l.memory_bytes = 16e9;
    l.memory_from = "test";
    l.disk_bytes = 50e9;
    l.disk_at = "/test";
    return l;
}
}  // namespace

TEST(Resources, ParticleCountsAreThoseOfTheScene) {
    for (const std::string& file :
         {std::string("zhou_1999/case.toml"), std::string("janosi_2004/case.toml"),
          std::string("larocque_2013/case.toml"), std::string("martin_moyce_1952/case.toml"),
          std::string("still_tank/case.toml")}) {
        const CaseConfig c = load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/" + file);
        const ResourceEstimate e = estimate_resources(c);
        ParticleStore store;
        const SceneInfo s = build_scene(c, effective_radius(c), 1e5, 1.0, store);
        // Fluid: exact, but for the lattice points under a gate (an upper bound, like
        // overlapping blocks would be).
        const double gate =
            c.gate.enabled ? s.wall_layers * std::ceil(c.gate.height / c.spacing) : 0.0;
        EXPECT_GE(e.fluid, static_cast<double>(s.n_fluid)) << file;
        EXPECT_LE(e.fluid, static_cast<double>(s.n_fluid) + gate) << file;
        // Boundary: the floor, walls and gate on their lattices (corner blocks counted with
        // the floor), within a row of particles.
        const double boundary = static_cast<double>(s.n_wall + s.n_dummy);
        EXPECT_NEAR(e.boundary, boundary, 2 * s.wall_layers + 1) << file;
    }
}

TEST(Resources, ScenesWithSolidsAreBoundedFromAbove) {
    // Solids, fills and polygons of water (issue 33): the estimate bounds the particles the
    // scene builds from above, as the resource check needs (the water's lattice over its
    // bounding box; the tank's walls as if no solid covered them; each solid's band at most
    // sqrt 2 layers x perimeter / l0 plus a block at each vertex). Measured at l0 = 0.02 m:
    // boundary 11,569 for 8,272 (the sill), 1,476 for 1,444 (the box), 4,223 for 1,732 (the
    // beach: the floor under it counted); fluid 32,498 for 32,258, 1,800 for 1,800, 1,480 for
    // 1,330 (the fill's bounding box).
    for (const std::string& file :
         {std::string("cadam_sill/case.toml"), std::string("obstacle_dam_break/case.toml"),
          std::string("beach/case.toml")}) {
        const CaseConfig c = load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/" + file,
                                            {"particles.spacing=0.02"});
        const ResourceEstimate e = estimate_resources(c);
        ParticleStore store;
        const SceneInfo s = build_scene(c, effective_radius(c), 1e5, 1.0, store);
        const double fluid = static_cast<double>(s.n_fluid);
        const double boundary = static_cast<double>(s.n_wall + s.n_dummy);
        EXPECT_GE(e.fluid, fluid) << file;
        EXPECT_GE(e.boundary, boundary) << file;
        std::printf("%s: fluid %.0f estimated for %.0f, boundary %.0f for %.0f\n", file.c_str(),
                    e.fluid, fluid, e.boundary, boundary);
    }
}

TEST(Resources, StepsAreTimeEndOverTheLargestStepTheLimitsAllow) {
    const CaseConfig c = zhou();
    const ResourceEstimate e = estimate_resources(c);
    // WC-MPS at the case's C = 0.85, l0 = 0.01 m, c0 = 35 m/s: dt <= 0.85 * 0.01 / 35 = 2.43e-4 s.
    EXPECT_NEAR(e.dt_upper_s, 0.85 * 0.01 / 35, 1e-15);
    EXPECT_EQ(e.steps, std::ceil(2.0 / e.dt_upper_s));
    EXPECT_EQ(e.probe_rows, 10001);  // 2 s every 2e-4 s, t = 0 included
    EXPECT_EQ(e.snapshots, 40 + 2);  // every 0.05 s, t = 0 and the end state
}

TEST(Resources, ARunThatCannotEndIsRefusedNamingTheKey) {
    std::string m = refusal(zhou({"time.end=1e9"}), roomy());
    EXPECT_NE(m.find("key 'time.end'"), std::string::npos) << m;
    EXPECT_NE(m.find("steps"), std::string::npos) << m;
    m = refusal(zhou({"time.dt_max=1e-12"}), roomy());
    EXPECT_NE(m.find("key 'time.dt_max'"), std::string::npos) << m;
}

TEST(Resources, ARunThatDoesNotFitInMemoryIsRefusedNamingTheKey) {
    // 1.8e9 particles: beyond the 32-bit index before memory is even asked.
    std::string m = refusal(zhou({"particles.spacing=2e-5", "time.end=1e-4"}), roomy());
    EXPECT_NE(m.find("key 'particles.spacing'"), std::string::npos) << m;
    // 2.9e7 particles at l0 = 2e-4 m: about 40 GB.
    m = refusal(zhou({"particles.spacing=2e-4", "time.end=1e-4"}), roomy());
    EXPECT_NE(m.find("key 'particles.spacing'"), std::string::npos) << m;
    EXPECT_NE(m.find("of memory"), std::string::npos) << m;
    // limits.max_memory sets the limit, and the message says so.
    CaseConfig c = zhou({"limits.max_memory=1e6"});
    ResourceLimits l = roomy();
    l.memory_bytes = *c.max_memory;
    l.memory_from = "limits.max_memory";
    m = refusal(c, l);
    EXPECT_NE(m.find("limits.max_memory"), std::string::npos) << m;
    // The process's own limits come out of resource_limits.
    const ResourceLimits mine = resource_limits(c, "/tmp");
    EXPECT_EQ(mine.memory_bytes, 1e6);
    EXPECT_EQ(mine.memory_from, "limits.max_memory");
    EXPECT_GT(mine.disk_bytes, 0);
}

TEST(Resources, AnOutputLargerThanTheDiskIsRefusedNamingTheKey) {
    std::string m = refusal(zhou({"output.snapshot_interval=1e-9"}), roomy());
    EXPECT_NE(m.find("key 'output.snapshot_interval'"), std::string::npos) << m;
    EXPECT_NE(m.find("free"), std::string::npos) << m;
    m = refusal(zhou({"output.probe_interval=1e-6", "time.end=3e4", "output.snapshots=false"}),
                roomy());
    EXPECT_NE(m.find("output.probe_interval"), std::string::npos) << m;
    // The shipped cases fit.
    EXPECT_EQ(refusal(zhou(), roomy()), "");
}

TEST(Resources, UsableCoresAreThoseOfTheAffinityMask) {
    cpu_set_t set;
    CPU_ZERO(&set);
    ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
    EXPECT_GE(usable_cores(), 1);
    EXPECT_LE(usable_cores(), CPU_COUNT(&set));
}

TEST(Resources, BytesArePrintedWithTheirUnit) {
    EXPECT_EQ(format_bytes(512), "512 B");
    EXPECT_EQ(format_bytes(3.4e6), "3.4 MB");
    EXPECT_EQ(format_bytes(2.1e9), "2.1 GB");
    EXPECT_EQ(format_bytes(INFINITY), "unlimited");
}

}  // namespace wcmps
