// SPDX-License-Identifier: MIT
#include "engine/case/loader.hpp"

#include "engine/case/presets.hpp"
#include "engine/case/schema.hpp"
#include "tests/support/scratch.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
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

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

std::string source_dir() {
    return WCMPS_SOURCE_DIR;
}

/// Every shipped case file, cases/*/*.toml.
std::vector<std::string> shipped_cases() {
    std::vector<std::string> out;
    for (const auto& d : std::filesystem::directory_iterator(source_dir() + "/cases"))
        if (d.is_directory() && d.path().filename() != "presets")  // presets: no cases
            for (const auto& f : std::filesystem::directory_iterator(d.path()))
                if (f.path().extension() == ".toml") out.push_back(f.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

/// A TOML value as text (with its type: 1 and 1.0 differ).
std::string node_text(const toml::node& n) {
    std::ostringstream os;
    n.visit([&os](const auto& v) { os << v; });
    return std::string(n.is_floating_point() ? "float " : "") + os.str();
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
    EXPECT_DOUBLE_EQ(c.mps.re, 4.0);
    EXPECT_DOUBLE_EQ(c.mps.beta, 0.97);
    EXPECT_DOUBLE_EQ(c.courant, 0.2);
    EXPECT_DOUBLE_EQ(c.mps.theta, 1.0);
    EXPECT_DOUBLE_EQ(c.sps.cs, 0.15);
    // The engine's default remedies: the quiet preset (docs/defaults.md), which puts the
    // symmetric gradient under the corrected one; without it the schema's cmps_i.
    EXPECT_TRUE(c.remedies.pnd_continuity);
    EXPECT_EQ(c.mps.gradient, kernels::GradientForm::Symmetric);
    EXPECT_EQ(load(kMinimal, {"remedies.preset=none"}).mps.gradient, kernels::GradientForm::CmpsI);
    EXPECT_FALSE(c.sound_speed.has_value());
    EXPECT_TRUE(c.mps.collision);
    ASSERT_EQ(c.water.size(), 1u);
    EXPECT_DOUBLE_EQ(c.water[0].y_min, 0.0);
    // The resolved TOML names every key with its value.
    EXPECT_NE(c.toml_text.find("courant = 0.2"), std::string::npos);
}

// The walls' delta follows the fluid's unless it is set (remedies.pnd_diffusion_walls).
TEST(CaseLoader, WallsPndDiffusionFollowsTheFluidsUnlessSet) {
    const std::vector<std::string> on{"remedies.preset=none", "remedies.pnd=continuity",
                                      "remedies.pnd_walls=true", "remedies.pnd_diffusion=0.6"};
    const CaseConfig a = load(kMinimal, on);
    EXPECT_DOUBLE_EQ(a.remedies.pnd_diffusion, 0.6);
    EXPECT_DOUBLE_EQ(a.remedies.pnd_diffusion_walls, 0.6);
    auto keys = on;
    keys.push_back("remedies.pnd_diffusion_walls=1.5");
    const CaseConfig b = load(kMinimal, keys);
    EXPECT_DOUBLE_EQ(b.remedies.pnd_diffusion, 0.6);
    EXPECT_DOUBLE_EQ(b.remedies.pnd_diffusion_walls, 1.5);
}

// remedies.preset = "quiet" fills the remedy keys the case leaves unset (docs/oscillations.md, "The
// quiet preset"), a key that is set wins, and the implicit solvers get none of them.
TEST(CaseLoader, QuietPresetFillsTheUnsetRemedyKeys) {
    using GF = kernels::GradientForm;
    const CaseConfig none = load(kMinimal, {"remedies.preset=none"});
    EXPECT_FALSE(none.remedies.pnd_continuity);
    EXPECT_EQ(none.mps.gradient, GF::CmpsI);
    // Unset, the preset is the schema's default, quiet (docs/defaults.md).
    EXPECT_EQ(load(kMinimal).remedies, load(kMinimal, {"remedies.preset=quiet"}).remedies);

    const CaseConfig q = load(kMinimal, {"remedies.preset=quiet"});
    EXPECT_TRUE(q.remedies.pnd_continuity);
    EXPECT_TRUE(q.remedies.pnd_walls);
    EXPECT_DOUBLE_EQ(q.remedies.pnd_diffusion, 0.6);
    EXPECT_DOUBLE_EQ(q.remedies.pnd_diffusion_walls, 1.0);
    EXPECT_DOUBLE_EQ(q.remedies.shifting, 2.0);
    EXPECT_TRUE(q.remedies.corrected_gradient);
    EXPECT_DOUBLE_EQ(q.remedies.corrected_gradient_det_min, 0.9);
    EXPECT_EQ(q.mps.gradient, GF::Symmetric);
    // The resolved case lists the filled values, so that the run's case.toml reproduces it.
    EXPECT_NE(q.toml_text.find("corrected_gradient_det_min = 0.9"), std::string::npos);

    // A key that is set wins, in the file or by --set.
    const CaseConfig s = load(kMinimal + "[remedies]\nshifting = 1.0\n",
                              {"remedies.preset=quiet", "mps.gradient=cmps_i"});
    EXPECT_DOUBLE_EQ(s.remedies.shifting, 1.0);
    EXPECT_EQ(s.mps.gradient, GF::CmpsI);
    EXPECT_TRUE(s.remedies.corrected_gradient);

    // The summation PND chosen over the preset's: no walls' continuity PND (which would need
    // it), the rest of the preset stays.
    const CaseConfig sum = load(kMinimal, {"remedies.preset=quiet", "remedies.pnd=summation"});
    EXPECT_FALSE(sum.remedies.pnd_continuity);
    EXPECT_FALSE(sum.remedies.pnd_walls);
    EXPECT_TRUE(sum.remedies.corrected_gradient);
    // The same with the wall pressure read from the fluid, which replaces the walls' PND.
    const CaseConfig wf = load(kMinimal, {"remedies.preset=quiet", "remedies.wall_pressure=fluid"});
    EXPECT_TRUE(wf.remedies.pnd_continuity);
    EXPECT_FALSE(wf.remedies.pnd_walls);
    EXPECT_TRUE(wf.remedies.wall_pressure_fluid);

    // The implicit solvers: nothing to cure, nothing filled (no "applies to wcmps only").
    for (const char* m : {"solver.method=mps", "solver.method=iisph"}) {
        const CaseConfig i = load(kMinimal, {"remedies.preset=quiet", m});
        EXPECT_FALSE(i.remedies.pnd_continuity) << m;
        EXPECT_FALSE(i.remedies.corrected_gradient) << m;
        EXPECT_DOUBLE_EQ(i.remedies.shifting, 0.0) << m;
        EXPECT_EQ(i.mps.gradient, GF::CmpsI) << m;
    }
    EXPECT_NE(error_of(kMinimal, {"remedies.preset=loud"}).find("remedies.preset"),
              std::string::npos);
}

// solver.precision: auto by default, which takes single for WC-MPS and double for the implicit
// solvers (their passes have no single-precision form: asking for single with them is refused,
// naming both keys) and beyond the rounding limit; the reason is kept for the banner and
// summary.json.
TEST(CaseLoader, PrecisionIsSingleForWcmpsByDefaultAndDoubleWhereSingleIsNotAllowed) {
    using kernels::Precision;
    const CaseConfig dflt = load(kMinimal, {});
    EXPECT_EQ(dflt.precision_choice, PrecisionChoice::Auto);
    EXPECT_EQ(dflt.precision, Precision::Single);
    EXPECT_NE(dflt.precision_reason.find("auto"), std::string::npos) << dflt.precision_reason;
    EXPECT_EQ(load(kMinimal, {"solver.precision=double"}).precision, Precision::Double);
    EXPECT_EQ(load(kMinimal, {"solver.precision=single"}).precision, Precision::Single);
    for (const char* m : {"solver.method=mps", "solver.method=iisph"}) {
        const std::string e = error_of(kMinimal, {"solver.precision=single", m});
        EXPECT_NE(e.find("solver.precision"), std::string::npos) << e;
        EXPECT_NE(e.find("wcmps"), std::string::npos) << e;
        const CaseConfig a = load(kMinimal, {m});
        EXPECT_EQ(a.precision, Precision::Double) << m;
        EXPECT_NE(a.precision_reason.find("only precision"), std::string::npos)
            << a.precision_reason;
    }
    EXPECT_NE(error_of(kMinimal, {"solver.precision=half"}).find("solver.precision"),
              std::string::npos);
    // The float coordinates round by 2^-25 of the extent, the modelled tank with its wall layers:
    // single is refused beyond 1e-4 l0, an extent of 3,355 l0, and auto takes double there.
    // kMinimal's tank, 1 m long, uncut (tank.truncate = false): l0 = 0.25 mm gives 1.2e-4 l0
    // (4,032 l0 with the walls), 0.5 mm 6e-5.
    const std::string uncut = "tank.truncate=false";
    const std::string far =
        error_of(kMinimal, {"solver.precision=single", "particles.spacing=0.00025", uncut});
    EXPECT_NE(far.find("solver.precision"), std::string::npos) << far;
    EXPECT_NE(far.find("rounds a coordinate"), std::string::npos) << far;
    const CaseConfig a = load(kMinimal, {"particles.spacing=0.00025", uncut});
    EXPECT_EQ(a.precision, Precision::Double);
    EXPECT_NE(a.precision_reason.find("rounds a coordinate"), std::string::npos)
        << a.precision_reason;
    EXPECT_EQ(
        load(kMinimal, {"solver.precision=single", "particles.spacing=0.0005", uncut}).precision,
        Precision::Single);
    EXPECT_EQ(load(kMinimal, {"particles.spacing=0.0005", uncut}).precision, Precision::Single);
    // Cut to the front's reach at time.end (0.1 s: about 0.66 m), the same l0 = 0.25 mm is 2,700
    // l0 long: single (the Jánosi case's 9.93 m channel is modelled as 2.455 m the same way).
    const CaseConfig cut = load(kMinimal, {"particles.spacing=0.00025"});
    EXPECT_EQ(cut.precision, Precision::Single) << cut.precision_reason;
}

// The options removed on 2026-12-18 (docs/notebook/2026-12-18-removed-options.md): a case or
// a --set that asks for a removed value is refused, saying so and what to do; the value the
// engine now always uses loads (old resolved cases and checkpoints list it) and is dropped.
TEST(CaseLoader, RemovedOptionsAreRefusedWithTheReasonAndTheNotebook) {
    const std::vector<std::pair<std::string, std::string>> removed{
        {"implicit_mps.weight", "koshizuka"}, {"sps.nut_gradient", "all"},
        {"walls.dummy_pressure", "eos"},      {"walls.dummy_pressure", "none"},
        {"remedies.pnd_rate", "divergence"},
    };
    const std::vector<std::pair<std::string, std::string>> kept{
        {"implicit_mps.weight", "cubic"},
        {"sps.nut_gradient", "fluid"},
        {"walls.dummy_pressure", "wall"},
        {"remedies.pnd_rate", "kernel"},
    };
    for (const auto& [key, value] : removed) {
        const std::string set = key + "=" + value;
        const std::string m = error_of(kMinimal, {set});
        EXPECT_EQ(m.find("--set " + set + ": key '" + key + "': \"" + value +
                         "\" was removed in this version: "),
                  0u)
            << m;
        EXPECT_NE(m.find("delete the key; see docs/notebook/2026-12-18-removed-options.md"),
                  std::string::npos)
            << m;
        // In the file: located at its line.
        const auto dot = key.find('.');
        const std::string file = kMinimal + "[" + key.substr(0, dot) + "]\n" + key.substr(dot + 1) +
                                 " = \"" + value + "\"\n";
        const std::string f = error_of(file);
        EXPECT_EQ(f.find("test.toml:16: key '" + key + "': \"" + value + "\" was removed"), 0u)
            << f;
    }
    const CaseConfig plain = load(kMinimal);
    for (const auto& [key, value] : kept) {
        const CaseConfig c = load(kMinimal, {key + "=" + value});
        EXPECT_EQ(c.toml_text, plain.toml_text) << key;
        const auto dot = key.find('.');
        EXPECT_EQ(c.toml_text.find(key.substr(dot + 1) + " = "), std::string::npos) << key;
    }
    // Not a string: refused as removed too.
    EXPECT_NE(error_of(kMinimal, {"sps.nut_gradient=3"}).find("this value was removed"),
              std::string::npos);
}

// Item 4 of the configuration work: the schema is the one place of each default. A minimal
// case resolves every key that has a default to exactly that default, and default_config()
// (for code that builds a configuration by hand) equals the minimal case's configuration.
TEST(CaseLoader, MinimalCaseResolvesEveryKeyToItsSchemaDefault) {
    // remedies.preset = "none": the default preset (quiet) fills its keys with its own values
    // (QuietPresetFillsTheUnsetRemedyKeys); every other key is the same with it.
    const CaseConfig c =
        load(kMinimal + "[probes.f]\nkind = \"front\"\n[remedies]\npreset = \"none\"\n");
    const toml::table resolved = toml::parse(c.toml_text);
    int checked = 0;
    for (const KeySpec& k : case_schema()) {
        if (k.def.empty() || k.def == "-") continue;
        std::string path(k.path);
        if (path.starts_with("water.*.")) path.replace(0, 8, "water.a.");
        if (path.starts_with("probes.*.")) {
            const std::string leaf = path.substr(9);
            const ProbeKeyUse* use = probe_key_use(leaf);
            if (use && !kind_in(use->optional, "front")) continue;  // front refuses it
            if (use && use->csv_reference_only) continue;           // no CSV reference
            path = "probes.f." + leaf;
        }
        if (path.starts_with("gate.")) continue;  // no [gate]: none of its keys
        if (path == "remedies.preset") continue;  // set to none above
        const toml::table d = toml::parse("v = " + std::string(k.def));
        const toml::node* got = resolved.at_path(path).node();
        ASSERT_NE(got, nullptr) << path;
        EXPECT_EQ(node_text(*got), node_text(*d.get("v"))) << path;
        ++checked;
    }
    EXPECT_GT(checked, 70);

    const CaseConfig m = load(kMinimal);
    const CaseConfig d = default_config();
    EXPECT_EQ(d.mps, m.mps);
    EXPECT_EQ(d.walls, m.walls);
    EXPECT_EQ(d.remedies, m.remedies);
    EXPECT_EQ(d.implicit_mps, m.implicit_mps);
    EXPECT_EQ(d.iisph, m.iisph);
    EXPECT_EQ(d.sps, m.sps);
    EXPECT_EQ(d.method, m.method);
    for (const auto& [a, b] : {std::pair{d.rho0, m.rho0},
                               {d.nu, m.nu},
                               {d.g, m.g},
                               {d.gamma, m.gamma},
                               {d.courant, m.courant},
                               {d.dt_max, m.dt_max},
                               {d.snapshot_interval, m.snapshot_interval},
                               {d.probe_interval, m.probe_interval},
                               {d.max_density_error, m.max_density_error},
                               {d.reference_lowpass_hz, m.reference_lowpass_hz}})
        EXPECT_EQ(a, b);
    EXPECT_EQ(d.osc_cutoffs_hz, m.osc_cutoffs_hz);
    EXPECT_EQ(d.tank.right, m.tank.right);
    EXPECT_EQ(d.tank.truncate, m.tank.truncate);
    EXPECT_EQ(d.hydrostatic_init, m.hydrostatic_init);
    // A probe's defaults: those the loader gives a kind that takes them all.
    const CaseConfig w =
        load(kMinimal, {"probes.p.kind=wall_pressure", "probes.p.y=0.1", "probes.p.diameter=0"});
    ProbeConfig p = default_probe();
    p.name = "p";
    p.kind = ProbeKind::WallPressure;
    p.y = 0.1;
    EXPECT_EQ(w.probes.at(0), p);
}

// One table of {name, value} per key that takes a name: the schema lists its names, the
// loader parses with it, and the printers name values with it.
TEST(CaseSchema, NamedKeysTakeTheNamesOfTheirTable) {
    const auto check = [](std::string_view path, const auto& table) {
        const KeySpec* spec = nullptr;
        for (const KeySpec& k : case_schema())
            if (k.path == path) spec = &k;
        ASSERT_NE(spec, nullptr) << path;
        ASSERT_EQ(spec->choices.size(), table.size()) << path;
        for (std::size_t i = 0; i < table.size(); ++i) {
            EXPECT_EQ(spec->choices[i], table[i].name) << path;
            EXPECT_EQ(value_of(table, table[i].name), table[i].value) << path;
            EXPECT_EQ(name_of(table, table[i].value), table[i].name) << path;
            for (std::size_t j = 0; j < i; ++j)
                EXPECT_FALSE(table[i].value == table[j].value) << path << " " << table[i].name;
        }
    };
    check("tank.right", kEndKinds);
    check("solver.method", kMethods);
    check("mps.gradient", kGradientForms);
    check("implicit_mps.source", kPpeSources);
    check("implicit_mps.laplacian", kPpeLaplacians);
    check("implicit_mps.preconditioner", kPreconditioners);
    check("iisph.error_measure", kErrorMeasures);
    check("iisph.boundary_volume", kBoundaryVolumes);
    check("remedies.pnd", kPndModes);
    check("remedies.pnd_diffusion_correction", kPndDiffusionCorrections);
    check("remedies.wall_pressure", kWallPressures);
    check("remedies.artificial_viscosity_pairs", kViscosityPairs);
    check("probes.*.kind", kProbeKinds);
    check("probes.*.wall", kWallSides);
    check("probes.*.method", kDepthMethods);
    check("probes.*.source", kPressureSources);
    EXPECT_STREQ(method_name(Method::Wcmps), "WC-MPS");
    EXPECT_STREQ(method_name(Method::Mps), "implicit MPS");
    EXPECT_STREQ(method_name(Method::Iisph), "IISPH");
    // Every enumerator is in its table: each loads by its name.
    for (const auto& e : kGradientForms)
        EXPECT_EQ(load(kMinimal, {"mps.gradient=" + std::string(e.name)}).mps.gradient, e.value);
    for (const auto& e : kMethods)
        EXPECT_EQ(load(kMinimal, {"solver.method=" + std::string(e.name)}).method, e.value);
}

// Presets are the files cases/presets/<name>.toml, embedded at build time: the embedded text is
// the file's, remedies.preset takes "none" and their names, an unknown name is refused naming
// them, and a preset fills exactly its file's keys where the case leaves them unset.
TEST(CaseLoader, PresetsAreTheEmbeddedPresetFiles) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/cases/presets"))
        if (e.path().extension() == ".toml") files.push_back(e.path().stem().string());
    std::sort(files.begin(), files.end());
    ASSERT_FALSE(files.empty());
    const auto choices = preset_choices();
    ASSERT_EQ(choices.size(), files.size() + 1);
    EXPECT_EQ(choices[0], "none");
    for (std::size_t i = 0; i < files.size(); ++i) {
        EXPECT_EQ(choices[i + 1], files[i]);
        EXPECT_EQ(preset_text(files[i]).value(),
                  read_file(source_dir() + "/cases/presets/" + files[i] + ".toml"))
            << files[i] << ": rebuild (cmake re-embeds the presets)";
    }
    const std::string m = error_of(kMinimal, {"remedies.preset=loud"});
    EXPECT_EQ(m.find("--set remedies.preset=loud: key 'remedies.preset': 'loud' is not a preset; "
                     "the presets are none, quiet"),
              0u)
        << m;
    // quiet fills its file's values and nothing else.
    const toml::table preset = toml::parse(preset_text("quiet").value());
    const toml::table plain = toml::parse(load(kMinimal).toml_text);
    const toml::table quiet = toml::parse(load(kMinimal, {"remedies.preset=quiet"}).toml_text);
    int filled = 0;
    for (const auto& [section, keys] : preset)
        for (const auto& [key, value] : *keys.as_table()) {
            const std::string path = std::string(section.str()) + "." + std::string(key.str());
            ASSERT_NE(quiet.at_path(path).node(), nullptr) << path;
            EXPECT_EQ(node_text(*quiet.at_path(path).node()), node_text(value)) << path;
            ++filled;
        }
    EXPECT_EQ(filled, 8);
    toml::table a = quiet, b = plain;
    for (const auto& [section, keys] : preset)
        for (const auto& [key, value] : *keys.as_table()) {
            a[section.str()].as_table()->erase(key.str());
            b[section.str()].as_table()->erase(key.str());
        }
    a["remedies"].as_table()->erase("preset");
    b["remedies"].as_table()->erase("preset");
    std::ostringstream sa, sb;
    sa << a;
    sb << b;
    EXPECT_EQ(sa.str(), sb.str());
    // The walls' two keys stay unfilled with remedies.wall_pressure = "fluid" (explicit rule of
    // the loader), and with pnd_walls = false set by the case; the rest of the preset stays.
    const CaseConfig wf = load(kMinimal, {"remedies.preset=quiet", "remedies.wall_pressure=fluid"});
    EXPECT_FALSE(wf.remedies.pnd_walls);
    EXPECT_DOUBLE_EQ(wf.remedies.pnd_diffusion_walls, 0.6);  // follows the fluid's: unset
    EXPECT_EQ(wf.toml_text.find("pnd_diffusion_walls"), std::string::npos);
    EXPECT_DOUBLE_EQ(wf.remedies.shifting, 2.0);
    const CaseConfig off = load(kMinimal, {"remedies.preset=quiet", "remedies.pnd_walls=false"});
    EXPECT_FALSE(off.remedies.pnd_walls);
    EXPECT_EQ(off.toml_text.find("pnd_diffusion_walls"), std::string::npos);
    // A key set to the preset's own value is the case's: an error in it names the --set.
    EXPECT_EQ(error_of(kMinimal, {"remedies.preset=quiet", "time.courant=0.4",
                                  "remedies.pnd_diffusion_walls=3"})
                  .find("--set remedies.pnd_diffusion_walls=3"),
              0u);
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
    EXPECT_EQ(c.mps.gradient, kernels::GradientForm::Cmps);
    EXPECT_FALSE(c.sps.enabled);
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
        {{"particles.spacing=1e-7"}, "tank.length", "200000 particle spacings"},
        {{"remedies.pnd_walls=true"}, "remedies.pnd_walls", "needs remedies.pnd"},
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
        // Explicit diffusion: delta C 2d l0^2/lambda S_max = 3 * 0.4 * 1.463 * 1.164 = 2.04 > 1.6
        // (a still tank blows up at 2.05); the message names the largest delta allowed,
        // 1.6/(0.4 * 1.463 * 1.164) = 2.35.
        {{"remedies.pnd=continuity", "remedies.pnd_diffusion=3", "time.courant=0.4"},
         "remedies.pnd_diffusion",
         "unstable at time.courant = 0.4 (delta C 2d l0^2/lambda S_max = 2.04 > 1.6, S_max = "
         "1.16 the lattice's worst mode): lower it below 2.35"},
        {{"remedies.pnd=continuity", "remedies.pnd_walls=true", "remedies.pnd_diffusion=1",
          "remedies.pnd_diffusion_walls=3", "time.courant=0.4"},
         "remedies.pnd_diffusion_walls",
         "unstable"},
    };
    for (const Case& c : cases) {
        // The remedies as set, without the default preset's.
        auto sets = c.sets;
        sets.insert(sets.begin(), "remedies.preset=none");
        const std::string m = error_of(kMinimal, sets);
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

TEST(CaseSchema, CasesReadmeHoldsTheGeneratedKeyTable) {
    // cases/README.md carries the generated table verbatim between its two marker lines
    // (tools/update_key_table.py writes it from `dambreak_dry --list-keys=markdown`).
    const std::string text = read_file(source_dir() + "/cases/README.md");
    const std::string begin =
        "<!-- key table: generated from engine/case/schema.cpp by tools/update_key_table.py -->\n";
    const std::string end = "<!-- end of the generated key table -->";
    const auto b = text.find(begin), e = text.find(end);
    ASSERT_NE(b, std::string::npos) << "cases/README.md lacks the key table's first marker";
    ASSERT_NE(e, std::string::npos) << "cases/README.md lacks the key table's last marker";
    EXPECT_EQ(text.substr(b + begin.size(), e - b - begin.size()), schema_markdown())
        << "cases/README.md is out of date: run tools/update_key_table.py";
}

// Issue 22, item 7: the default column says which kinds require a probe key (it said
// "optional"), and which take it.
TEST(CaseSchema, KeyTableNamesTheProbeKindsThatRequireOrTakeEachKey) {
    const std::string md = schema_markdown();
    const auto row = [&md](const std::string& key) {
        const auto b = md.find("| `probes.<name>." + key + "` |");
        return b == std::string::npos ? std::string() : md.substr(b, md.find('\n', b) - b);
    };
    EXPECT_NE(row("x").find("| required for depth and velocity_profile |"), std::string::npos)
        << row("x");
    // y: required for a sensor on a tank wall, which the loader checks (not one on a body).
    EXPECT_NE(row("y").find("| optional for wall_pressure |"), std::string::npos) << row("y");
    EXPECT_NE(row("diameter").find("| required for wall_pressure |"), std::string::npos);
    EXPECT_NE(row("threshold").find("| required for bore |"), std::string::npos);
    EXPECT_NE(row("times").find("| required for surface_profile and velocity_profile |"),
              std::string::npos);
    EXPECT_NE(row("wall").find("| \"right\" for wall_pressure and column_height |"),
              std::string::npos);
    EXPECT_NE(row("reference_t_scale").find("with a CSV reference"), std::string::npos);
    // Every probe key's row names each kind its rule names (the loader's table, item 2).
    for (const ProbeKeyUse& u : probe_key_uses()) {
        const std::string r = row(std::string(u.key));
        ASSERT_FALSE(r.empty()) << u.key;
        EXPECT_EQ(r.find("| optional |"), std::string::npos) << r;
        for (const std::string_view kinds : {u.required, u.optional}) {
            if (kinds.empty()) continue;
            EXPECT_TRUE(r.find(kind_list(kinds)) != std::string::npos ||
                        r.find("for every kind") != std::string::npos)
                << r;
        }
    }
    // The table and the schema name the same probe keys.
    std::size_t probe_keys = 0;
    for (const KeySpec& k : case_schema())
        if (k.path.starts_with("probes.*.") && k.path != "probes.*.kind") {
            ++probe_keys;
            EXPECT_NE(probe_key_use(k.path.substr(9)), nullptr) << k.path;
        }
    EXPECT_EQ(probe_keys, probe_key_uses().size());
}

// Item 6: `--list-keys` is for a terminal: no Markdown, no HTML escapes.
TEST(CaseSchema, PlainTextListHasNoMarkupAndEveryKey) {
    const std::string t = schema_text();
    EXPECT_EQ(t.find("&lt;"), std::string::npos);
    EXPECT_EQ(t.find("| `"), std::string::npos);
    EXPECT_EQ(t.find('`'), std::string::npos);
    for (const KeySpec& k : case_schema()) {
        std::string p(k.path);
        for (auto i = p.find('*'); i != std::string::npos; i = p.find('*'))
            p.replace(i, 1, "<name>");
        EXPECT_NE(t.find("\n" + p + "  ("), std::string::npos) << p;
    }
    EXPECT_NE(t.find("probes.<name>.x  (number, m)\n    required for depth and velocity_profile; "
                     "any other kind refuses it\n"),
              std::string::npos);
}

// Item 1: a block of a few particles is all free surface; the loader used to take anything
// wider than one spacing (the Zhou case at l0 = 0.3 m "completed" with one fluid particle).
TEST(CaseLoader, WaterBlockOfFewerThanFourSpacingsIsRefusedWithTheMinimumAndTheReason) {
    // 0.2 m at 0.06 m: 3 layers.
    std::string m = error_of(kMinimal, {"particles.spacing=0.06"});
    EXPECT_NE(m.find("key 'water.a': is 3 particle spacings high"), std::string::npos) << m;
    EXPECT_NE(m.find("at least 4 in x and in y"), std::string::npos) << m;
    EXPECT_NE(m.find("re = 4 l0"), std::string::npos) << m;
    EXPECT_NE(m.find("particles.spacing <= 0.0571 m"), std::string::npos) << m;
    // A thin second block (a 3-layer film) is refused, a 4-layer one loads.
    const std::vector<std::string> film{"water.b.x_min=0.3", "water.b.x_max=0.9"};
    auto thin = film, four = film;
    thin.push_back("water.b.y_max=0.03");
    four.push_back("water.b.y_max=0.04");
    m = error_of(kMinimal, thin);
    EXPECT_NE(m.find("key 'water.b': is 3 particle spacings high"), std::string::npos) << m;
    EXPECT_EQ(load(kMinimal, four).water.size(), 2u);
    // Narrow in x.
    m = error_of(kMinimal, {"water.a.x_max=0.02"});
    EXPECT_NE(m.find("key 'water.a': is 2 particle spacings wide"), std::string::npos) << m;
    // The shipped Zhou case at l0 = 0.3 m.
    try {
        load_case_file(source_dir() + "/cases/zhou_1999/case.toml", {"particles.spacing=0.3"});
        ADD_FAILURE() << "the Zhou case at l0 = 0.3 m loaded";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("key 'water.column': is 2 particle spacings high"),
                  std::string::npos)
            << e.what();
    }
}

TEST(CaseLoader, TallestColumnOfFewerThanEightSpacingsIsRefused) {
    // 0.2 m at 0.03 m: 7 layers (each block has at least 4).
    const std::string m = error_of(kMinimal, {"particles.spacing=0.03"});
    EXPECT_NE(m.find("key 'water.a': is the tallest water column, 7 particle spacings high"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("at least 8, twice the kernel radius re = 4 l0"), std::string::npos) << m;
    EXPECT_NE(m.find("particles.spacing <= 0.0266 m"), std::string::npos) << m;
    EXPECT_NO_THROW(load(kMinimal, {"particles.spacing=0.025"}));  // 8 layers
}

// Item 3: blocks may touch, not overlap (the scene would fill the overlap from the block whose
// name sorts first, on two lattices compressed for different depths).
TEST(CaseLoader, OverlappingWaterBlocksAreRefusedAndTouchingOnesLoad) {
    // A downstream layer drawn under the reservoir: [0, 1] x [0, 0.05] against [0, 0.3] x [0, 0.2].
    const std::vector<std::string> under{"water.bed.x_min=0", "water.bed.x_max=1.0",
                                         "water.bed.y_max=0.05"};
    const std::string m = error_of(kMinimal, under);
    EXPECT_NE(m.find("key 'water.bed': overlaps water.a on x = 0..0.3 m, y = 0..0.05 m"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("may touch but not overlap"), std::string::npos) << m;
    // The same layer starting where the reservoir ends, and a block on top of another.
    const CaseConfig c =
        load(kMinimal, {"water.bed.x_min=0.3", "water.bed.x_max=1.0", "water.bed.y_max=0.05",
                        "water.top.x_min=0", "water.top.x_max=0.3", "water.top.y_min=0.2",
                        "water.top.y_max=0.3"});
    EXPECT_EQ(c.water.size(), 3u);
    // The shipped wet-bed case is built that way.
    EXPECT_EQ(load_case_file(source_dir() + "/cases/janosi_2004/case.toml").water.size(), 2u);
}

namespace {
/// kMinimal with one probe [probes.p] of `kind`, holding the keys its kind requires.
std::vector<std::string> probe_of(const std::string& kind) {
    std::vector<std::string> s{"probes.p.kind=" + kind};
    if (kind == "depth" || kind == "velocity_profile") s.push_back("probes.p.x=0.5");
    if (kind == "wall_pressure") {
        s.push_back("probes.p.y=0.1");
        s.push_back("probes.p.diameter=0.05");
    }
    if (kind == "bore") s.push_back("probes.p.threshold=0.05");
    if (kind == "surface_profile" || kind == "velocity_profile")
        s.push_back("probes.p.times=[0.05]");
    return s;
}
}  // namespace

// Item 2: a probe key its kind does not use is refused like an unknown key (it would do
// nothing). The cases of issue 22 first, written out.
TEST(CaseLoader, ProbeKeysTheKindDoesNotUseAreRefused) {
    struct Case {
        std::string kind, set, key;
    };
    const std::vector<Case> cases{
        {"depth", "probes.p.y=0.1", "y"},
        {"depth", "probes.p.diameter=0.05", "diameter"},
        {"wall_pressure", "probes.p.x=0.5", "x"},
        {"front", "probes.p.x=0.5", "x"},
        {"wall_pressure", "probes.p.method=surface", "method"},
        {"depth", "probes.p.threshold=0.05", "threshold"},
        {"surface_profile", "probes.p.threshold=0.05", "threshold"},
        {"depth", "probes.p.times=[0.05]", "times"},
        {"velocity_profile", "probes.p.x_min=0.1", "x_min"},
        {"depth", "probes.p.x_max=0.5", "x_max"},
        {"depth", "probes.p.wall=left", "wall"},
        {"bore", "probes.p.wall=left", "wall"},
        {"front", "probes.p.width=0.04", "width"},
        {"wall_pressure", "probes.p.width=0.04", "width"},
        {"depth", "probes.p.source=fluid", "source"},
        {"column_height", "probes.p.source=fluid", "source"},
        {"surface_profile", "probes.p.peer_file=x.csv", "peer_file"},
        {"front", "probes.p.reference_t_scale=2", "reference_t_scale"},
        {"bore", "probes.p.reference_value_scale=2", "reference_value_scale"},
    };
    for (const Case& c : cases) {
        auto sets = probe_of(c.kind);
        sets.push_back(c.set);
        const std::string m = error_of(kMinimal, sets);
        EXPECT_EQ(m.find("--set " + c.set + ": key 'probes.p." + c.key + "': "), 0u) << m;
        if (c.key.starts_with("reference_"))
            EXPECT_NE(m.find("scales the columns of a CSV reference"), std::string::npos) << m;
        else
            EXPECT_NE(m.find("has no effect on a " + c.kind + " probe"), std::string::npos) << m;
    }
    // With a reference = "shallow_water" the scales do nothing either.
    auto sw = probe_of("front");
    sw.push_back("probes.p.reference=shallow_water");
    sw.push_back("probes.p.reference_t_scale=2");
    EXPECT_NE(error_of(kMinimal, sw).find("scales the columns of a CSV reference"),
              std::string::npos);
    // A CSV reference on a profile would not be read.
    auto csv = probe_of("surface_profile");
    csv.push_back("probes.p.reference=profile.csv");
    EXPECT_NE(error_of(kMinimal, csv).find("is compared with \"shallow_water\" only"),
              std::string::npos);
}

// Item 2, every row of the table: each kind takes the keys it uses and refuses the others.
TEST(CaseLoader, EveryProbeKindTakesTheKeysItUsesAndRefusesTheRest) {
    const auto value = [](std::string_view key) -> std::string {
        if (key == "times") return "[0.05]";
        if (key == "wall") return "left";
        if (key == "method") return "surface";
        if (key == "source") return "fluid";
        if (key == "reference") return "shallow_water";
        if (key == "peer_file") return "x.csv";
        if (key == "x" || key == "x_max") return "0.5";
        return "0.05";  // x_min, threshold, y, diameter, width, the scales
    };
    const KeySpec* kind_spec = nullptr;
    for (const KeySpec& k : case_schema())
        if (k.path == "probes.*.kind") kind_spec = &k;
    ASSERT_NE(kind_spec, nullptr);
    for (const std::string_view kind_name : kind_spec->choices) {
        const std::string kind(kind_name);
        EXPECT_NO_THROW(load(kMinimal, probe_of(kind))) << kind;
        for (const ProbeKeyUse& u : probe_key_uses()) {
            const std::string key(u.key);
            const bool uses = kind_in(u.required, kind) || kind_in(u.optional, kind);
            if (kind_in(u.required, kind)) continue;  // probe_of sets it
            auto sets = probe_of(kind);
            sets.push_back("probes.p." + key + "=" + value(key));
            if (!uses) {
                const std::string m = error_of(kMinimal, sets);
                EXPECT_NE(m.find("key 'probes.p." + key + "': has no effect on a " + kind),
                          std::string::npos)
                    << m;
            } else if (key == "solid" || key == "at") {
                // A sensor on a body takes the two together and no y: SolidKeys tests them.
                continue;
            } else if (!u.csv_reference_only && key != "peer_file" &&
                       !(key == "reference" &&
                         (kind == "depth" || kind == "wall_pressure" || kind == "column_height"))) {
                EXPECT_NO_THROW(load(kMinimal, sets)) << kind << " " << key;
            }
        }
    }
}

// Item 2: the resolved case lists only the keys each probe's kind uses, so that it loads again.
TEST(CaseLoader, ResolvedCaseListsOnlyTheProbeKeysOfEachKind) {
    const CaseConfig c = load_case_file(source_dir() + "/cases/zhou_1999/case.toml");
    const toml::table t = toml::parse(c.toml_text);
    std::vector<std::string> front;
    for (const auto& [k, v] : *t.at_path("probes.front").as_table())
        front.emplace_back(k.str());
    EXPECT_EQ(front, (std::vector<std::string>{"kind", "peer_file", "reference"}));
    const toml::table& h1 = *t.at_path("probes.H1").as_table();
    for (const char* k : {"wall", "source", "times", "y", "diameter", "threshold"})
        EXPECT_FALSE(h1.contains(k)) << k;
    for (const char* k : {"x", "width", "method", "reference", "reference_t_scale"})
        EXPECT_TRUE(h1.contains(k)) << k;
}

// Item 2: [implicit_mps] and [iisph] keys are not refused with another solver.method: the
// resolved case lists every solver's keys (so a run's case.toml, --print-case and a checkpoint's
// case load again), and one case file runs every method with --set solver.method=... .
TEST(CaseLoader, OtherSolversKeysAreKeptNotRefused) {
    const std::string tuned = kMinimal + "[implicit_mps]\nsource = \"hs\"\n[iisph]\neta = 1e-3\n";
    for (const char* m : {"wcmps", "mps", "iisph"}) {
        const CaseConfig c = load(tuned, {std::string("solver.method=") + m});
        EXPECT_EQ(c.implicit_mps.source, PpeSource::Hs) << m;
        EXPECT_DOUBLE_EQ(c.iisph.eta, 1e-3) << m;
    }
}

// Item 2: every shipped case loads with every method, and so does every run of the sweeps
// (tools/sweeps/*.toml, as tools/sweep.py runs them: the app's embedded case or --case, and the
// --set arguments of the spec and of the run).
TEST(CaseLoader, EveryShippedCaseLoadsWithEveryMethod) {
    const auto cases = shipped_cases();
    EXPECT_GE(cases.size(), 6u);
    for (const std::string& f : cases)
        for (const char* m : {"wcmps", "mps", "iisph"})
            EXPECT_NO_THROW(load_case_file(f, {std::string("solver.method=") + m}))
                << f << " with " << m;
}

TEST(CaseLoader, EverySweepRunLoads) {
    // tools/sweep.py runs spec args + [[run]] args; tools/stability_map.py runs spec args +
    // [[map]] args + --set <x.key>=<x value> --set <y.key>=<y value> over the grid.
    const auto args_of = [](const toml::node_view<const toml::node>& v) {
        std::vector<std::string> a;
        if (const toml::array* arr = v.as_array())
            for (const toml::node& n : *arr)
                a.push_back(n.value_or(std::string()));
        return a;
    };
    const auto text_of = [](const toml::node& n) {  // as Python's f"{value}" prints it
        if (const auto* i = n.as_integer()) return std::to_string(i->get());
        std::array<char, 32> buf{};
        const double v = n.value_or(0.0);
        return std::string(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr);
    };
    int runs = 0;
    for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/tools/sweeps")) {
        if (e.path().extension() != ".toml") continue;
        const toml::table spec = toml::parse_file(e.path().string());
        const std::string app = spec["app"].value_or(std::string("dambreak_dry"));
        const std::string embedded = app == "dambreak_wet" ? "janosi_2004" : "zhou_1999";
        struct Entry {
            std::string label;
            std::vector<std::string> args;
            bool refused = false;  // a map's x at or past its refused_from: the loader must refuse
        };
        std::vector<Entry> list;
        if (const toml::array* rs = spec["run"].as_array())
            for (const toml::node& r : *rs) {
                const toml::table& rt = *r.as_table();
                auto a = args_of(spec["args"]);
                const auto more = args_of(rt["args"]);
                a.insert(a.end(), more.begin(), more.end());
                list.push_back({rt["label"].value_or(std::string("?")), a});
            }
        if (const toml::array* ms = spec["map"].as_array())
            for (const toml::node& m : *ms) {
                const toml::table& mt = *m.as_table();
                const std::string xk = mt.at_path("x.key").value_or(std::string());
                const std::string yk = mt.at_path("y.key").value_or(std::string());
                const double refused_from = mt["refused_from"].value_or(1e300);
                for (const toml::node& xv : *mt.at_path("x.values").as_array())
                    for (const toml::node& yv : *mt.at_path("y.values").as_array()) {
                        auto a = args_of(spec["args"]);
                        const auto more = args_of(mt["args"]);
                        a.insert(a.end(), more.begin(), more.end());
                        a.insert(a.end(), {"--set", xk + "=" + text_of(xv), "--set",
                                           yk + "=" + text_of(yv)});
                        list.push_back({mt["name"].value_or(std::string("?")) + " " +
                                            a[a.size() - 3] + " " + a.back(),
                                        a, xv.value_or(0.0) >= refused_from});
                    }
            }
        EXPECT_FALSE(list.empty()) << e.path() << " has no [[run]] or [[map]]";
        for (const auto& [label, args, refused] : list) {
            std::string file = source_dir() + "/cases/" + embedded + "/case.toml";
            std::vector<std::string> sets;
            for (std::size_t k = 0; k + 1 < args.size(); ++k) {
                if (args[k] == "--set")
                    sets.push_back(args[++k]);
                else if (args[k] == "--case")
                    file = source_dir() + "/" + args[++k];
            }
            try {
                load_case_file(file, sets);
                if (refused)
                    ADD_FAILURE() << e.path().filename() << ": " << label
                                  << ": loads, but the map expects the loader to refuse it";
            } catch (const CaseError& ex) {
                if (!refused)
                    ADD_FAILURE() << e.path().filename() << ": " << label << ": " << ex.what();
            }
            ++runs;
        }
    }
    EXPECT_GT(runs, 100);
}

// Item 5: a value from --set that fails a check is reported as the --set, also for the checks
// of several keys (after the schema's), and a value of the file by its line.
TEST(CaseLoader, ProblemsAreReportedWhereTheValueCameFrom) {
    EXPECT_EQ(error_of(kMinimal, {"particles.spacing=-0.01"}),
              "--set particles.spacing=-0.01: key 'particles.spacing': must be > 0 (got -0.01)");
    EXPECT_EQ(error_of(kMinimal, {"water.a.x_min=0.4"}),
              "--set water.a.x_min=0.4: key 'water.a.x_max': must exceed x_min");
    EXPECT_EQ(error_of(kMinimal, {"eos.sound_speed=fast"}),
              "--set eos.sound_speed=fast: key 'eos.sound_speed': must be a number (unit: m/s)");
    // Values of the file: its line, for the schema's checks and for the later ones.
    std::string t = kMinimal;
    t.replace(t.find("spacing = 0.01"), 14, "spacing = -0.01");
    EXPECT_EQ(error_of(t).find("test.toml:12: key 'particles.spacing': must be > 0"), 0u)
        << error_of(t);
    t = kMinimal;
    t.replace(t.find("x_min = 0.0"), 11, "x_min = 0.4");
    EXPECT_EQ(error_of(t), "test.toml:9: key 'water.a.x_max': must exceed x_min");
    // A key filled by its default is named with the file; a missing key of a table made by
    // --set with that --set.
    EXPECT_EQ(error_of(kMinimal, {"probes.g.kind=depth"}),
              "--set probes.g.kind=depth: key 'probes.g.x': is required for a depth probe");
    // The preset's values with the line of remedies.preset.
    const std::string preset = kMinimal + "[remedies]\npreset = \"quiet\"\n";
    EXPECT_EQ(error_of(preset, {"remedies.pnd_diffusion=3", "time.courant=0.4"})
                  .find("--set remedies.pnd_diffusion=3: key 'remedies.pnd_diffusion': = 3 makes"),
              0u);
}

// Item 8: --print-case (the resolved text) prints the shortest text that reads back to each
// double, and the printed case loads to the identical configuration, for every shipped case.
TEST(CaseLoader, PrintedCaseIsShortAndLoadsToTheIdenticalConfig) {
    const CaseConfig m = load(kMinimal);
    EXPECT_NE(m.toml_text.find("xsph = 0.05\n"), std::string::npos) << m.toml_text;
    EXPECT_NE(m.toml_text.find("viscosity = 1e-06\n"), std::string::npos) << m.toml_text;
    EXPECT_NE(m.toml_text.find("density = 1000.0\n"), std::string::npos) << m.toml_text;
    for (const char* digits : {"0000000", "9999999"})
        EXPECT_EQ(m.toml_text.find(digits), std::string::npos) << m.toml_text;
    for (const std::string& f : shipped_cases())
        for (const char* method : {"wcmps", "mps", "iisph"}) {
            const CaseConfig c = load_case_file(f, {std::string("solver.method=") + method});
            CaseConfig again = load_case_text(c.toml_text, "<printed>", c.case_dir);
            EXPECT_EQ(again.toml_text, c.toml_text) << f;
            again.source_path = c.source_path;
            EXPECT_TRUE(again == c) << f << " with " << method;
        }
    // Names and strings that need quoting and escapes read back too.
    const CaseConfig q =
        load(kMinimal + "[water.\"lower block\"]\nx_min = 0.3\nx_max = 0.9\ny_max = 0.05\n" +
                 "[probes.\"gauge 1\"]\nkind = \"front\"\n",
             {"case.description=\"a \\\"quoted\\\" \\\\ tab\\t é\""});
    const CaseConfig q2 = load(q.toml_text);
    EXPECT_EQ(q2.description, "a \"quoted\" \\ tab\t é");
    EXPECT_EQ(q2.water[0].name, "a");
    EXPECT_EQ(q2.water[1].name, "lower block");
    EXPECT_EQ(q2.probes.at(0).name, "gauge 1");
    EXPECT_EQ(q2.toml_text, q.toml_text);
}

// The keys --help says a restart may change are those restart_signature() leaves out.
TEST(CaseLoader, RestartSignatureIgnoresExactlyTimeEndDescriptionOutputReferenceOscillation) {
    const std::string zhou = source_dir() + "/cases/zhou_1999/case.toml";
    const std::string base = restart_signature(load_case_file(zhou));
    for (const char* s : {"time.end=3", "case.description=other", "output.snapshot_interval=0.1",
                          "output.checkpoint_steps=7", "reference.lowpass_hz=10",
                          "reference.time_origin=3.3", "oscillation.spatial=false"})
        EXPECT_EQ(restart_signature(load_case_file(zhou, {s})), base) << s;
    for (const char* s : {"particles.spacing=0.02", "probes.H1.x=2.7", "solver.method=mps",
                          "case.name=other", "time.courant=0.2", "limits.max_lost_particles=3"})
        EXPECT_NE(restart_signature(load_case_file(zhou, {s})), base) << s;
}

// Cases resolved before issue 22 (checkpoints, a run's case.toml) list every probe key at its
// default whatever the kind: they still load, to the restart signature of their case file.
TEST(CaseLoader, CasesResolvedBeforeIssue22StillLoadAndMatchTheirCaseFile) {
    const std::string data = source_dir() + "/tests/engine/data/resolved_before_issue22/";
    for (const char* name : {"zhou_1999", "martin_moyce_1952", "janosi_2004", "larocque_2013"}) {
        const std::string dir = source_dir() + "/cases/" + name;
        const CaseConfig old_resolved = load_case_text(read_file(data + name + ".resolved.toml"),
                                                       std::string(name) + ".resolved", dir);
        // These two case files ran plain WC-MPS then, the default before the quiet preset
        // (docs/defaults.md); their resolved cases say so, and a restart of them stays plain.
        const std::string n(name);
        const std::vector<std::string> then = n == "martin_moyce_1952" || n == "janosi_2004"
                                                  ? std::vector<std::string>{"remedies.preset=none"}
                                                  : std::vector<std::string>{};
        const CaseConfig from_file =
            load_case_text(read_file(data + name + ".case.toml"), std::string(name), dir, then);
        EXPECT_EQ(restart_signature(old_resolved), restart_signature(from_file)) << name;
        EXPECT_EQ(old_resolved.probes, from_file.probes) << name;
    }
    // A user's probe with such a key (not all nine of the old resolver's) is still refused.
    EXPECT_NE(error_of(kMinimal, {"probes.p.kind=front", "probes.p.wall=right"})
                  .find("has no effect on a front probe"),
              std::string::npos);
}

namespace {
namespace fs = std::filesystem;

/// A scratch case folder holding the files `files` (relative path -> text).
fs::path case_folder(const std::string& name,
                     const std::vector<std::pair<std::string, std::string>>& files) {
    const fs::path dir = test::scratch_root("wcmps_loader") / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& [rel, text] : files) {
        fs::create_directories((dir / rel).parent_path());
        std::ofstream(dir / rel) << text;
    }
    return dir;
}

const std::string kGood = "t_s,h_m\n0.0,0.0\n0.05,0.01\n0.1,0.02\n";
const std::string kWithGauge =
    kMinimal + "[probes.g]\nkind = \"depth\"\nx = 0.5\nreference = \"ref/g.csv\"\n";
}  // namespace

// Item 4: a reference CSV is read at load; a bad one is refused naming the file and the line
// (it used to become an "error" entry of summary.json at the end of the run).
TEST(CaseLoader, ReferenceFilesAreCheckedAtLoad) {
    struct Case {
        std::string text, problem;
    };
    const std::vector<Case> cases{
        {"t_s,h_m\n0.0,0.0\n0.05,abc\n",
         "g.csv:3: expected two numbers (time, value), got '0.05,abc'"},
        {"t_s,h_m\n0.0,0.0\n",
         "g.csv: 1 data row(s) after the header; a series needs at least two"},
        {"t_s,h_m\n", "g.csv: 0 data row(s)"},
        {"t_s,h_m\n0.0,0.0\n0.05,0.01\n0.05,0.02\n",
         "g.csv:4: time 0.05 does not increase (the row before: 0.05)"},
        {"t_s,h_m\n0.1,0.0\n0.05,0.01\n", "g.csv:3: time 0.05 does not increase"},
        {"t_s,h_m\n0.0,0.0\n0.05,nan\n", "g.csv:3: expected two numbers"},
    };
    for (const Case& c : cases) {
        const fs::path dir = case_folder("refs", {{"ref/g.csv", c.text}});
        try {
            load_case_text(kWithGauge, "test.toml", dir.string());
            ADD_FAILURE() << "loaded with " << c.text;
        } catch (const CaseError& e) {
            const std::string m = e.what();
            EXPECT_EQ(m.find("test.toml:18: key 'probes.g.reference': " + (dir / "ref").string()),
                      0u)
                << m;
            EXPECT_NE(m.find(c.problem), std::string::npos) << m;
        }
    }
    const fs::path dir = case_folder("refs_missing", {});
    try {
        load_case_text(kWithGauge, "test.toml", dir.string());
        ADD_FAILURE() << "loaded without its reference";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("ref/g.csv: cannot open"), std::string::npos)
            << e.what();
    }
    // A folder (or a device) in its place is not read.
    const fs::path odd = case_folder("refs_folder", {{"ref/g.csv/x", kGood}});
    try {
        load_case_text(kWithGauge, "test.toml", odd.string());
        ADD_FAILURE() << "loaded with a folder as its reference";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("ref/g.csv: not a regular file"), std::string::npos)
            << e.what();
    }
    EXPECT_NO_THROW(load_case_text(kWithGauge, "test.toml",
                                   case_folder("refs_good", {{"ref/g.csv", kGood}}).string()));
}

// Item 4: each peers/*/<peer_file> is checked as a reference, and one must exist.
TEST(CaseLoader, PeerFilesAreCheckedAtLoad) {
    const std::string text = kWithGauge + "peer_file = \"g.csv\"\n";
    const auto error_in = [&text](const fs::path& dir) {
        try {
            load_case_text(text, "test.toml", dir.string());
        } catch (const CaseError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string m = error_in(case_folder("peers_none", {{"ref/g.csv", kGood}}));
    EXPECT_NE(m.find("key 'probes.g.peer_file': no folder of "), std::string::npos) << m;
    EXPECT_NE(m.find("peers holds a file g.csv"), std::string::npos) << m;
    m = error_in(case_folder(
        "peers_bad",
        {{"ref/g.csv", kGood}, {"peers/a/g.csv", kGood}, {"peers/b/g.csv", "t,h\n0,0\n0.1,x\n"}}));
    EXPECT_NE(m.find("key 'probes.g.peer_file': "), std::string::npos) << m;
    EXPECT_NE(m.find("peers/b/g.csv:3: expected two numbers"), std::string::npos) << m;
    EXPECT_EQ(error_in(case_folder(
                  "peers_good",
                  {{"ref/g.csv", kGood}, {"peers/a/g.csv", kGood}, {"peers/b/other.csv", "junk"}})),
              "");
}

// Item 4: when the case folder itself is gone (a checkpoint's, the embedded case's), the case
// still loads, so that a run can be continued: a warning, and the references are dropped.
TEST(CaseLoader, ReferencesOfACaseFolderThatIsGoneAreDroppedWithAWarning) {
    const std::string text = kWithGauge + "peer_file = \"g.csv\"\n";
    const CaseConfig c = load_case_text(text, "<checkpoint x.h5>", "/nonexistent/case/folder");
    ASSERT_EQ(c.warnings.size(), 1u);
    EXPECT_EQ(c.warnings[0].find("<checkpoint x.h5>: the case folder /nonexistent/case/folder no "
                                 "longer exists: probes.g.reference, probes.g.peer_file not read"),
              0u)
        << c.warnings[0];
    ASSERT_EQ(c.probes.size(), 1u);
    EXPECT_EQ(c.probes[0].reference, "");
    EXPECT_EQ(c.probes[0].peer_file, "");
    // The resolved case still names them (the restart signature is the case's).
    EXPECT_NE(c.toml_text.find("reference = \"ref/g.csv\""), std::string::npos);
    EXPECT_TRUE(load(kMinimal).warnings.empty());
}

}  // namespace wcmps
