// SPDX-License-Identifier: MIT
#include "engine/case_loader.hpp"

#include "engine/case_schema.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

namespace wcmps {

namespace {
const std::string kMinimal = R"(
[case]
name = "t"
[tank]
length = 1.0
height = 0.5
[water.a]
x_min = 0.0
x_max = 0.3
y_max = 0.2
[particles]
spacing = 0.01
[time]
end = 0.1
)";

CaseConfig load(const std::string& text, std::vector<std::string> sets = {}) {
    return load_case_text(text, "test.toml", ".", sets);
}

/// The CaseError message for `text` (fails the test if it loads).
std::string error_of(const std::string& text, std::vector<std::string> sets = {}) {
    try {
        load(text, sets);
    } catch (const CaseError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a CaseError";
    return "";
}
}  // namespace

TEST(CaseLoader, MinimalCaseGetsTheDocumentedDefaults) {
    const CaseConfig c = load(kMinimal);
    EXPECT_EQ(c.name, "t");
    EXPECT_DOUBLE_EQ(c.spacing, 0.01);
    EXPECT_DOUBLE_EQ(c.rho0, 1000.0);
    EXPECT_DOUBLE_EQ(c.nu, 1e-6);
    EXPECT_DOUBLE_EQ(c.g, 9.81);
    EXPECT_DOUBLE_EQ(c.re_over_l0, 4.0);
    EXPECT_DOUBLE_EQ(c.beta, 0.97);
    EXPECT_DOUBLE_EQ(c.courant, 0.2);
    EXPECT_DOUBLE_EQ(c.theta, 1.0);
    EXPECT_DOUBLE_EQ(c.cs, 0.15);
    EXPECT_EQ(c.gradient, kernels::GradientForm::CmpsI);
    EXPECT_FALSE(c.sound_speed.has_value());
    EXPECT_TRUE(c.collision);
    ASSERT_EQ(c.water.size(), 1u);
    EXPECT_DOUBLE_EQ(c.water[0].y_min, 0.0);
    // The resolved TOML names every key with its value.
    EXPECT_NE(c.toml_text.find("courant = 0.2"), std::string::npos);
}

// The walls' delta follows the fluid's unless it is set (remedies.pnd_diffusion_walls).
TEST(CaseLoader, WallsPndDiffusionFollowsTheFluidsUnlessSet) {
    const std::vector<std::string> on{"remedies.pnd=continuity", "remedies.pnd_walls=true",
                                      "remedies.pnd_diffusion=0.6"};
    const CaseConfig a = load(kMinimal, on);
    EXPECT_DOUBLE_EQ(a.pnd_diffusion, 0.6);
    EXPECT_DOUBLE_EQ(a.pnd_diffusion_walls, 0.6);
    auto keys = on;
    keys.push_back("remedies.pnd_diffusion_walls=1.5");
    const CaseConfig b = load(kMinimal, keys);
    EXPECT_DOUBLE_EQ(b.pnd_diffusion, 0.6);
    EXPECT_DOUBLE_EQ(b.pnd_diffusion_walls, 1.5);
}

// remedies.preset = "quiet" fills the remedy keys the case leaves unset (README, "The quiet
// preset"), a key that is set wins, and the implicit solvers get none of them.
TEST(CaseLoader, QuietPresetFillsTheUnsetRemedyKeys) {
    using GF = kernels::GradientForm;
    const CaseConfig none = load(kMinimal);
    EXPECT_FALSE(none.pnd_continuity);
    EXPECT_EQ(none.gradient, GF::CmpsI);

    const CaseConfig q = load(kMinimal, {"remedies.preset=quiet"});
    EXPECT_TRUE(q.pnd_continuity);
    EXPECT_TRUE(q.pnd_kernel_rate);
    EXPECT_TRUE(q.pnd_walls);
    EXPECT_DOUBLE_EQ(q.pnd_diffusion, 0.6);
    EXPECT_DOUBLE_EQ(q.pnd_diffusion_walls, 1.0);
    EXPECT_DOUBLE_EQ(q.shifting, 2.0);
    EXPECT_TRUE(q.corrected_gradient);
    EXPECT_DOUBLE_EQ(q.corrected_gradient_det_min, 0.9);
    EXPECT_EQ(q.gradient, GF::Symmetric);
    // The resolved case lists the filled values, so that the run's case.toml reproduces it.
    EXPECT_NE(q.toml_text.find("corrected_gradient_det_min = 0.9"), std::string::npos);

    // A key that is set wins, in the file or by --set.
    const CaseConfig s = load(kMinimal + "[remedies]\nshifting = 1.0\n",
                              {"remedies.preset=quiet", "mps.gradient=cmps_i"});
    EXPECT_DOUBLE_EQ(s.shifting, 1.0);
    EXPECT_EQ(s.gradient, GF::CmpsI);
    EXPECT_TRUE(s.corrected_gradient);

    // The summation PND chosen over the preset's: no walls' continuity PND (which would need
    // it), the rest of the preset stays.
    const CaseConfig sum = load(kMinimal, {"remedies.preset=quiet", "remedies.pnd=summation"});
    EXPECT_FALSE(sum.pnd_continuity);
    EXPECT_FALSE(sum.pnd_walls);
    EXPECT_TRUE(sum.corrected_gradient);
    // The same with the wall pressure read from the fluid, which replaces the walls' PND.
    const CaseConfig wf = load(kMinimal, {"remedies.preset=quiet", "remedies.wall_pressure=fluid"});
    EXPECT_TRUE(wf.pnd_continuity);
    EXPECT_FALSE(wf.pnd_walls);
    EXPECT_TRUE(wf.wall_pressure_fluid);

    // The implicit solvers: nothing to cure, nothing filled (no "applies to wcmps only").
    for (const char* m : {"solver.method=mps", "solver.method=iisph"}) {
        const CaseConfig i = load(kMinimal, {"remedies.preset=quiet", m});
        EXPECT_FALSE(i.pnd_continuity) << m;
        EXPECT_FALSE(i.corrected_gradient) << m;
        EXPECT_DOUBLE_EQ(i.shifting, 0.0) << m;
        EXPECT_EQ(i.gradient, GF::CmpsI) << m;
    }
    EXPECT_NE(error_of(kMinimal, {"remedies.preset=loud"}).find("remedies.preset"),
              std::string::npos);
}

TEST(CaseLoader, EverySchemaDefaultParsesAndRespectsItsRange) {
    for (const KeySpec& k : case_schema()) {
        if (k.def.empty() || k.def == "-") continue;
        if (k.type == KeyType::Number || k.type == KeyType::Integer) {
            const double v = std::stod(std::string(k.def));
            EXPECT_TRUE(k.min_open ? v > k.min : v >= k.min) << k.path;
            EXPECT_LE(v, k.max) << k.path;
        }
    }
}

TEST(CaseLoader, SetOverridesUseTheSchemaKeyNames) {
    const CaseConfig c =
        load(kMinimal,
             {"time.end=0.5", "particles.spacing=0.02", "eos.sound_speed=25", "mps.gradient=cmps",
              "sps.enabled=false", "probes.g.kind=depth", "probes.g.x=0.5"});
    EXPECT_DOUBLE_EQ(c.t_end, 0.5);
    EXPECT_DOUBLE_EQ(c.spacing, 0.02);
    ASSERT_TRUE(c.sound_speed);
    EXPECT_DOUBLE_EQ(*c.sound_speed, 25.0);
    EXPECT_EQ(c.gradient, kernels::GradientForm::Cmps);
    EXPECT_FALSE(c.sps);
    ASSERT_EQ(c.probes.size(), 1u);
    EXPECT_DOUBLE_EQ(c.probes[0].x, 0.5);
}

TEST(CaseLoader, MalformedFileNamesLine) {
    const std::string m = error_of("[case\nname = 1\n");
    EXPECT_NE(m.find("test.toml:1"), std::string::npos) << m;
    EXPECT_NE(m.find("malformed"), std::string::npos) << m;
}

TEST(CaseLoader, UnknownKeyIsAnErrorWithASuggestion) {
    std::string t = kMinimal;
    t.replace(t.find("spacing"), 7, "spacng");
    const std::string m = error_of(t);
    EXPECT_NE(m.find("unknown key 'particles.spacng'"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'particles.spacing'"), std::string::npos) << m;
}

TEST(CaseLoader, UnknownSetKeyIsAnError) {
    const std::string m = error_of(kMinimal, {"time.ends=1"});
    EXPECT_NE(m.find("--set time.ends=1"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'time.end'"), std::string::npos) << m;
    EXPECT_NE(error_of(kMinimal, {"time.end"}).find("expected KEY=VALUE"), std::string::npos);
}

TEST(CaseLoader, ImpossibleValuesNameKeyAndProblem) {
    struct Case {
        std::vector<std::string> sets;
        std::string key, problem;
    };
    const std::vector<Case> cases{
        {{"particles.spacing=-0.01"}, "particles.spacing", "must be > 0"},
        {{"particles.spacing=0"}, "particles.spacing", "must be > 0"},
        {{"time.courant=2.5"}, "time.courant", "must be <= 2"},
        {{"time.end=-1"}, "time.end", "must be > 0"},
        {{"eos.sound_speed=0"}, "eos.sound_speed", "must be > 0"},
        {{"mps.re=1.5"}, "mps.re", "must be >= 2"},
        {{"mps.theta=2"}, "mps.theta", "must be <= 1"},
        {{"water.a.x_max=1.5"}, "water.a.x_max", "outside the tank"},
        {{"water.a.y_max=0.9"}, "water.a.y_max", "above the tank walls"},
        {{"water.a.x_min=0.4"}, "water.a.x_max", "must exceed x_min"},
        {{"mps.gradient=magic"}, "mps.gradient", "not one of"},
        {{"time.end=\"soon\""}, "time.end", "must be a number"},
        {{"sps.enabled=3"}, "sps.enabled", "must be true or false"},
        {{"walls.layers=2.5"}, "walls.layers", "must be an integer"},
        {{"probes.p.kind=depth"}, "probes.p.x", "required"},
        {{"probes.p.kind=depth", "probes.p.x=7"}, "probes.p.x", "outside the tank"},
        {{"probes.p.kind=wall_pressure", "probes.p.y=0.1"}, "probes.p.diameter", "required"},
        {{"probes.p.kind=wall_pressure", "probes.p.y=0.1", "probes.p.diameter=0.004",
          "probes.p.source=wall"},
         "probes.p.diameter",
         "at least particles.spacing with source = \"wall\""},
        {{"particles.spacing=1e-7"}, "tank.length", "200000 particle spacings"},
        {{"remedies.pnd_walls=true"}, "remedies.pnd_walls", "needs remedies.pnd"},
        {{"remedies.pnd=continuity", "remedies.pnd_rate=divergence", "remedies.pnd_walls=true"},
         "remedies.pnd_walls",
         "needs remedies.pnd"},
        {{"remedies.pnd=continuity", "remedies.pnd_diffusion_walls=1"},
         "remedies.pnd_diffusion_walls",
         "needs remedies.pnd_walls"},
        {{"remedies.pnd=continuity", "remedies.pnd_walls=true", "remedies.pnd_diffusion=0",
          "remedies.pnd_diffusion_walls=1"},
         "remedies.pnd_diffusion_walls",
         "needs remedies.pnd_diffusion > 0"},
        {{"remedies.pnd=continuity", "remedies.pnd_walls=true", "remedies.pnd_diffusion_walls=3.5"},
         "remedies.pnd_diffusion_walls",
         "must be <= 3"},
        // Explicit diffusion: delta C 2d l0^2/lambda = 3 * 0.4 * 1.463 = 1.76 > 1 (a still tank
        // blows up there); the message names the largest delta allowed, 1/(0.4 * 1.463) = 1.71.
        {{"remedies.pnd=continuity", "remedies.pnd_diffusion=3", "time.courant=0.4"},
         "remedies.pnd_diffusion",
         "unstable at time.courant = 0.4 (delta C 2d l0^2/lambda = 1.76 > 1): lower it below 1.71"},
        {{"remedies.pnd=continuity", "remedies.pnd_walls=true", "remedies.pnd_diffusion=1",
          "remedies.pnd_diffusion_walls=3", "time.courant=0.4"},
         "remedies.pnd_diffusion_walls",
         "unstable"},
    };
    for (const Case& c : cases) {
        const std::string m = error_of(kMinimal, c.sets);
        EXPECT_NE(m.find("'" + c.key + "'"), std::string::npos) << c.sets[0] << ": " << m;
        EXPECT_NE(m.find(c.problem), std::string::npos) << c.sets[0] << ": " << m;
    }
}

TEST(CaseLoader, MissingRequiredKey) {
    std::string t = kMinimal;
    t.erase(t.find("[time]"));
    const std::string m = error_of(t);
    EXPECT_NE(m.find("'time.end'"), std::string::npos) << m;
    EXPECT_NE(m.find("required"), std::string::npos) << m;
}

TEST(CaseLoader, NoWaterIsAnError) {
    std::string t = kMinimal;
    const auto b = t.find("[water.a]");
    t.erase(b, t.find("[particles]") - b);
    EXPECT_NE(error_of(t).find("at least one [water.<name>]"), std::string::npos);
}

TEST(CaseLoader, FileThatDoesNotExist) {
    try {
        load_case_file("/nonexistent/case.toml");
        FAIL();
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
}

TEST(CaseLoader, ShippedZhouCaseLoads) {
    const CaseConfig c =
        load_case_file(std::string(WCMPS_SOURCE_DIR) + "/cases/zhou_1999/case.toml");
    EXPECT_EQ(c.name, "zhou_1999");
    EXPECT_DOUBLE_EQ(c.tank.length, 3.22);
    EXPECT_EQ(c.probes.size(), 4u);
}

TEST(CaseSchema, CasesReadmeDocumentsEveryKey) {
    // cases/README.md carries the generated key table verbatim (`dambreak_dry --list-keys`).
    std::ifstream in(std::string(WCMPS_SOURCE_DIR) + "/cases/README.md");
    ASSERT_TRUE(in) << "cases/README.md missing";
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(schema_markdown()), std::string::npos)
        << "cases/README.md is out of date: paste the output of `dambreak_dry --list-keys`";
}

}  // namespace wcmps
