// SPDX-License-Identifier: MIT
/// \file
/// \brief Typed case configuration (SI units) built from a validated case file.
///
/// The case file names only the scene and the numerical choices; everything the engine derives
/// (n0, lambda, dummy layers, c0 when absent, the time step) is computed in Simulation and
/// reported in the summary. The keys, units, defaults and ranges are in case_schema.hpp: the
/// members that mirror a key are value-initialised here (the schema holds every default;
/// default_config() gives a configuration with them, for code that builds one by hand).
///
/// Each key whose value is a name (solver.method, mps.gradient, probes.<name>.kind, ...) has one
/// table of {name, value} pairs below, beside its enum (or its bool): the loader parses with
/// it, the schema lists its allowed values from it, and the printers (method_name(), the
/// summary) name values with it.
#pragma once

#include "engine/core/options.hpp"
#include "engine/core/types.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wcmps {

/// One value of a key that takes a name: the name the case file writes, the value it stands
/// for, and (for solver.method) the label the banner and summary.json print.
template <class E>
struct Named {
    std::string_view name;
    E value;
    std::string_view label = {};
};

/// The names of a table, in its order (the schema's allowed values).
template <class E, std::size_t N>
constexpr std::array<std::string_view, N> names_of(const std::array<Named<E>, N>& table) {
    std::array<std::string_view, N> out{};
    for (std::size_t i = 0; i < N; ++i)
        out[i] = table[i].name;
    return out;
}

/// The entry of `value` in `table` (every table lists every value of its enum).
template <class E, std::size_t N>
constexpr const Named<E>& entry_of(const std::array<Named<E>, N>& table, E value) {
    for (const Named<E>& e : table)
        if (e.value == value) return e;
    return table[0];
}

/// The name of `value` as the case file writes it.
template <class E, std::size_t N>
constexpr std::string_view name_of(const std::array<Named<E>, N>& table, E value) {
    return entry_of(table, value).name;
}

/// The value named `name`, or nothing.
template <class E, std::size_t N>
constexpr std::optional<E> value_of(const std::array<Named<E>, N>& table, std::string_view name) {
    for (const Named<E>& e : table)
        if (e.name == name) return e.value;
    return std::nullopt;
}

/// water.<name>.shape
enum class WaterShape { Box, Polygon, Fill };
inline constexpr std::array<Named<WaterShape>, 3> kWaterShapes{{
    {"box", WaterShape::Box},
    {"polygon", WaterShape::Polygon},
    {"fill", WaterShape::Fill},
}};

using Point2 = std::array<Real, 2>;  ///< [x, y] [m]

/// A ring of a water body's region: its points [m], and whether it is a hole of the outer ring
/// before it.
struct WaterRing {
    bool hole = false;
    std::vector<Point2> points;
    bool operator==(const WaterRing&) const = default;
};

/// A body of water ([water.<name>]): a box (the keys x_min .. y_max, on its own lattice from its
/// lower left corner), a polygon, or everything connected to a seed point below a level (the
/// last two on the tank's lattice, method.md §7.3).
struct WaterBlock {
    std::string name;
    Real x_min{}, x_max{}, y_min{}, y_max{};  ///< the box, or the bounding box of the region [m]
    WaterShape shape = WaterShape::Box;
    std::vector<Point2> points;  ///< polygon: the outline as given [m]
    Point2 seed{};               ///< fill: a point of the water [m]
    Real level = 0;              ///< fill: the still-water level [m]
    /// polygon and fill: the region the water fills, as the loader drew it (an outer ring,
    /// then its holes, for each polygon of it) [m]
    std::vector<WaterRing> region;
    bool operator==(const WaterBlock&) const = default;
};

enum class EndKind { Wall, Outflow };
/// tank.right
inline constexpr std::array<Named<EndKind>, 2> kEndKinds{{
    {"wall", EndKind::Wall},
    {"outflow", EndKind::Outflow},
}};

struct TankConfig {
    Real length{};  ///< inner length [m], left wall at x = 0
    Real height{};  ///< wall height [m], floor at y = 0
    EndKind right{};
    bool truncate{};  ///< cut the channel where the water cannot reach before time.end
    bool operator==(const TankConfig&) const = default;
};

struct GateConfig {
    bool enabled = false;  ///< a [gate] table is given
    Real x{};              ///< upstream face of the gate [m]
    Real lift_speed{};     ///< upward speed once lifting [m/s]
    Real lift_start{};     ///< time the lift starts [s]
    Real height{};         ///< gate height [m]
    bool instant{};        ///< removed at lift_start instead of lifted
    bool operator==(const GateConfig&) const = default;
};

/// solids.<name>.shape
enum class SolidShape { Box, Polygon, Circle, Polyline, Profile };
inline constexpr std::array<Named<SolidShape>, 5> kSolidShapes{{
    {"box", SolidShape::Box},
    {"polygon", SolidShape::Polygon},
    {"circle", SolidShape::Circle},
    {"polyline", SolidShape::Polyline},
    {"profile", SolidShape::Profile},
}};
/// solids.<name>.close: the side of an open line (polyline, profile) the solid lies on.
enum class SolidSide { Below, Above, Left, Right };
inline constexpr std::array<Named<SolidSide>, 4> kSolidSides{{
    {"below", SolidSide::Below},
    {"above", SolidSide::Above},
    {"left", SolidSide::Left},
    {"right", SolidSide::Right},
}};

/// A solid of the scene ([solids.<name>]); the keys a shape does not use keep these values.
/// The shape is drawn, rotated by `rotate` about `pivot` (absent: its centroid), shifted by
/// `offset`, then united with the solids named in `add` and cut by those in `subtract` (each
/// drawn the same way). A solid named in another's add or subtract is a part of it, not a
/// body of its own (engine/scene/solids.hpp).
struct SolidConfig {
    std::string name;
    SolidShape shape{};
    Real x_min{}, x_max{}, y_min{}, y_max{};  ///< box [m]
    std::vector<Point2> points;               ///< polygon's outer ring, polyline, profile [m]
    std::vector<std::vector<Point2>> holes;   ///< polygon's holes [m]
    Point2 centre{};                          ///< circle [m]
    Real radius{};                            ///< circle [m]
    std::string file;                         ///< profile CSV (x_m, y_m), case-folder relative
    SolidSide close{};                        ///< polyline, profile: where the solid lies
    Real rotate{};                            ///< counter-clockwise [deg]
    std::optional<Point2> pivot;              ///< of the rotation [m] (absent: the centroid)
    Point2 offset{};                          ///< shift after the rotation [m]
    std::vector<std::string> add, subtract;   ///< names of solids united with / cut from it
    std::optional<Point2> moment_about;       ///< of its load [m] (absent: its centroid)
    bool operator==(const SolidConfig&) const = default;
};

enum class ProbeKind {
    Depth,
    WallPressure,
    Front,
    ColumnHeight,
    Bore,
    SurfaceProfile,
    VelocityProfile,
};
/// probes.<name>.kind
inline constexpr std::array<Named<ProbeKind>, 7> kProbeKinds{{
    {"depth", ProbeKind::Depth},
    {"wall_pressure", ProbeKind::WallPressure},
    {"front", ProbeKind::Front},
    {"column_height", ProbeKind::ColumnHeight},
    {"bore", ProbeKind::Bore},
    {"surface_profile", ProbeKind::SurfaceProfile},
    {"velocity_profile", ProbeKind::VelocityProfile},
}};
enum class DepthMethod { Surface, Volume };
/// probes.<name>.method
inline constexpr std::array<Named<DepthMethod>, 2> kDepthMethods{{
    {"surface", DepthMethod::Surface},
    {"volume", DepthMethod::Volume},
}};
enum class WallSide { Left, Right };
/// probes.<name>.wall
inline constexpr std::array<Named<WallSide>, 2> kWallSides{{
    {"left", WallSide::Left},
    {"right", WallSide::Right},
}};
/// What a wall_pressure sensor reads: the wall layer's pressure interpolated along the wall
/// (Wall, the default) or the fluid's pressure interpolated onto its face (Fluid; probes.hpp).
enum class PressureSource { Wall, Fluid };
/// probes.<name>.source
inline constexpr std::array<Named<PressureSource>, 2> kPressureSources{{
    {"wall", PressureSource::Wall},
    {"fluid", PressureSource::Fluid},
}};

/// A probe. The keys a probe's kind does not use keep the values of default_probe() (the
/// schema's defaults); the optional keys without a default keep the "absent" values below.
struct ProbeConfig {
    std::string name;
    ProbeKind kind{};
    Real x{};         ///< gauge position (depth) [m]
    Real y{};         ///< sensor centre height (wall_pressure) [m]
    Real diameter{};  ///< sensor diameter (wall_pressure) [m]
    Real width{};     ///< strip width for depth/column_height [m] (0: 4 l0)
    WallSide wall{};
    DepthMethod method{};
    PressureSource source{};
    std::string reference;         ///< experimental series (CSV, relative to the case folder)
    std::string peer_file;         ///< other solvers' series: <case_dir>/peers/*/<peer_file>
    Real reference_t_scale{};      ///< seconds per unit of the reference's time column
    Real reference_value_scale{};  ///< SI units per unit of the reference's value column
    std::vector<Real> times;       ///< profiles: sampling times [s]
    Real x_min = 0;                ///< surface_profile: start [m] (absent: 0)
    Real x_max = -1;               ///< surface_profile: end [m] (absent, < 0: tank end)
    Real threshold = 0;            ///< bore: depth marking the bore [m]
    std::string solid;             ///< wall_pressure on a body: its name (absent: on `wall`)
    Point2 at{};                   ///< wall_pressure on a body: the point snapped to it [m]
    /// wall_pressure on a body, found at load: the face's centre on the body's wetted outline,
    /// its unit tangent and its normal from the water into the body, the body's id.
    Point2 face_point{}, face_tangent{}, face_normal{};
    std::int32_t body = -1;
    Real bed = 0;  ///< depth: the top of the solid under the gauge, found at load [m]
    bool is_profile() const {
        return kind == ProbeKind::SurfaceProfile || kind == ProbeKind::VelocityProfile;
    }
    bool operator==(const ProbeConfig&) const = default;
};

/// Pressure solver (key solver.method).
enum class Method { Wcmps, Mps, Iisph };
/// solver.method, with the labels of the banner and summary.json
inline constexpr std::array<Named<Method>, 3> kMethods{{
    {"wcmps", Method::Wcmps, "WC-MPS"},
    {"mps", Method::Mps, "implicit MPS"},
    {"iisph", Method::Iisph, "IISPH"},
}};
/// The method's name as the banner and summary.json write it.
constexpr const char* method_name(Method m) {
    return entry_of(kMethods, m).label.data();  // the labels are literals
}
/// mps.gradient (the forms: engine/core/options.hpp, method.md §1.4)
inline constexpr std::array<Named<kernels::GradientForm>, 6> kGradientForms{{
    {"cmps", kernels::GradientForm::Cmps},
    {"cmps_i", kernels::GradientForm::CmpsI},
    {"plain", kernels::GradientForm::Plain},
    {"min", kernels::GradientForm::MinI},
    {"symmetric", kernels::GradientForm::Symmetric},
    {"pnd", kernels::GradientForm::PndWeighted},
}};
/// solver.precision as the case asks for it (method.md §1.9): auto, the loader's choice (single
/// where WC-MPS runs and the tank's extent allows it, double elsewhere), or one of the two.
enum class PrecisionChoice { Auto, Double, Single };
/// solver.precision
inline constexpr std::array<Named<PrecisionChoice>, 3> kPrecisionChoices{{
    {"auto", PrecisionChoice::Auto},
    {"double", PrecisionChoice::Double},
    {"single", PrecisionChoice::Single},
}};
/// The name of a resolved precision, as the banner, --print-case and summary.json write it.
constexpr const char* precision_name(kernels::Precision p) {
    return p == kernels::Precision::Single ? "single" : "double";
}
/// Poisson-equation source and Laplacian of implicit MPS (method.md §3.1, §3.3).
enum class PpeSource { Pnd, Mixed, Hs, HsEcs };
/// implicit_mps.source
inline constexpr std::array<Named<PpeSource>, 4> kPpeSources{{
    {"pnd", PpeSource::Pnd},
    {"mixed", PpeSource::Mixed},
    {"hs", PpeSource::Hs},
    {"hs_ecs", PpeSource::HsEcs},
}};
enum class PpeLaplacian { Standard, Hl };
/// implicit_mps.laplacian
inline constexpr std::array<Named<PpeLaplacian>, 2> kPpeLaplacians{{
    {"standard", PpeLaplacian::Standard},
    {"hl", PpeLaplacian::Hl},
}};

// Keys whose two names stand for a switch of the configuration (the member named in each).
/// remedies.pnd -> RemediesConfig::pnd_continuity
inline constexpr std::array<Named<bool>, 2> kPndModes{{
    {"summation", false},
    {"continuity", true},
}};
/// remedies.pnd_diffusion_correction -> RemediesConfig::pnd_diffusion_gradient
inline constexpr std::array<Named<bool>, 2> kPndDiffusionCorrections{{
    {"hydrostatic", false},
    {"gradient", true},
}};
/// remedies.wall_pressure -> RemediesConfig::wall_pressure_fluid
inline constexpr std::array<Named<bool>, 2> kWallPressures{{
    {"eos", false},
    {"fluid", true},
}};
/// remedies.artificial_viscosity_pairs -> RemediesConfig::av_compressive_only
inline constexpr std::array<Named<bool>, 2> kViscosityPairs{{
    {"approaching", true},
    {"all", false},
}};
/// implicit_mps.preconditioner -> ImplicitMpsConfig::incomplete_cholesky
inline constexpr std::array<Named<bool>, 2> kPreconditioners{{
    {"ic", true},
    {"jacobi", false},
}};
/// iisph.error_measure -> IisphConfig::absolute_error
inline constexpr std::array<Named<bool>, 2> kErrorMeasures{{
    {"absolute", true},
    {"signed", false},
}};
/// iisph.boundary_volume -> IisphConfig::lattice_volume
inline constexpr std::array<Named<bool>, 2> kBoundaryVolumes{{
    {"lattice", true},
    {"akinci", false},
}};

/// Keys mps.*: the MPS operators WC-MPS and implicit MPS share (method.md §1).
struct MpsConfig {
    Real re{};  ///< effective radius re / l0 [1]
    Real beta{};
    kernels::GradientForm gradient{};
    Real theta{};
    bool clip_negative{};
    bool collision{};
    Real collision_distance{};  ///< in l0
    Real collision_restitution{};
    bool operator==(const MpsConfig&) const = default;
};

/// Keys walls.*. The dummies take their wall-layer parent's pressure plus rho0 g (y_w - y)
/// (method.md §1.7; walls.dummy_pressure, which chose otherwise, was removed).
struct WallsConfig {
    int layers{};  ///< 0: derived from re
    bool operator==(const WallsConfig&) const = default;
};

/// Keys remedies.*: the pressure-oscillation remedies of WC-MPS (method.md §4), independent
/// switches. The continuity PND is advanced by the exact kernel rate (method.md §4.2).
struct RemediesConfig {
    bool pnd_continuity{};              ///< evolve the fluid PND by the continuity equation
    Real pnd_diffusion{};               ///< delta of the PND diffusion (continuity mode) [1]
    Real pnd_diffusion_walls{};         ///< delta of the wall layer's PND diffusion [1]
    bool pnd_diffusion_gradient{};      ///< diffusion corrected by the renormalised gradient
    bool pnd_walls{};                   ///< wall-layer particles on the continuity PND too
    bool wall_pressure_fluid{};         ///< wall-layer pressure from the fluid (Adami et al. 2012)
    Real shifting{};                    ///< Fickian shifting coefficient A (0: off) [1]
    bool corrected_gradient{};          ///< corrective-matrix pressure gradient
    Real corrected_gradient_det_min{};  ///< det M bound, in units of the lattice 1/d^2
    Real pressure_smoothing{};          ///< kappa of the hydrostatic-corrected Shepard smoothing
    Real artificial_viscosity{};        ///< alpha of the acoustic viscosity alpha l0 c0 [1]
    bool av_compressive_only{};         ///< acoustic viscosity on approaching pairs only
    Real dpc{};             ///< lambda_c of the dynamic pair-wise collision (0: off) [1]
    Real dpc_distance{};    ///< reach of the DPC, in l0
    Real bulk_viscosity{};  ///< alpha of the bulk-viscous pressure [1]
    bool operator==(const RemediesConfig&) const = default;
};

/// Keys implicit_mps.* (method.md §3). The weight is the cubic (1 - r/re)^3 of WC-MPS.
struct ImplicitMpsConfig {
    PpeSource source{};
    PpeLaplacian laplacian{};
    Real re_density{};    ///< in l0
    Real re_laplacian{};  ///< in l0
    Real tolerance{};     ///< relative residual [1]
    int max_iterations{};
    Real compressibility{};  ///< alpha [1/Pa]
    Real gamma_r{};
    bool incomplete_cholesky{};
    bool operator==(const ImplicitMpsConfig&) const = default;
};

/// Keys iisph.* (method.md §5).
struct IisphConfig {
    Real eta{};             ///< average density error tolerated [1]
    bool absolute_error{};  ///< stop on the mean |error| (else the signed mean)
    Real omega{};
    Real xsph{};        ///< XSPH viscosity coefficient c [1]
    Real warm_start{};  ///< Jacobi initial guess, fraction of p(t - dt) [1]
    int min_iterations{};
    int max_iterations{};
    int retries{};          ///< halvings of dt for a step whose iteration stalls at the cap
    Real h{};               ///< smoothing length, in l0
    bool lattice_volume{};  ///< boundary volume m/rho0 (else Akinci 1/sum W)
    bool operator==(const IisphConfig&) const = default;
};

/// Keys sps.* (method.md §2). The gradient of nu_t takes fluid neighbours only.
struct SpsConfig {
    bool enabled{};
    Real cs{};
    bool operator==(const SpsConfig&) const = default;
};

struct CaseConfig {
    std::string name;
    std::string description;
    std::string source_path;  ///< file it was read from ("<embedded>" for the built-in case)
    std::string case_dir;     ///< folder of the case file (reference data are relative to it)

    TankConfig tank;
    std::vector<WaterBlock> water;
    GateConfig gate;
    std::vector<SolidConfig> solids;  ///< [solids.<name>], in name order

    Real spacing{};           ///< l0 [m]
    bool hydrostatic_init{};  ///< compress the initial lattice to hydrostatic density
    Real rho0{};              ///< [kg/m^3]
    Real nu{};                ///< kinematic viscosity [m^2/s]
    Real g{};                 ///< gravity (acts in -y) [m/s^2]

    std::optional<Real> sound_speed;  ///< c0 [m/s]; derived when absent
    Real gamma{};

    MpsConfig mps;
    WallsConfig walls;
    RemediesConfig remedies;
    Method method{};
    PrecisionChoice precision_choice{};  ///< solver.precision as given
    kernels::Precision precision{};      ///< of the heavy neighbour passes, as resolved
    std::string precision_reason;        ///< why, for the banner and summary.json
    ImplicitMpsConfig implicit_mps;
    IisphConfig iisph;
    SpsConfig sps;

    Real t_end{};
    Real courant{};
    Real dt_max{};

    Real snapshot_interval{};
    Real probe_interval{};
    bool snapshots{};
    long checkpoint_steps{};          ///< steps between checkpoints (0: off)
    Real checkpoint_wall_interval{};  ///< wall time between checkpoints [s] (0: off)

    std::optional<Real> max_memory;  ///< memory the run may use [B] (default: what is available)
    Real max_density_error{};
    int max_lost_particles{};

    std::vector<ProbeConfig> probes;
    Real reference_time_origin{};         ///< time of release in the references' clock [s]
    Real reference_lowpass_hz{};          ///< low-pass cut-off for the filtered errors [Hz]
    std::vector<Real> osc_cutoffs_hz;     ///< oscillation statistics cut-offs [Hz]
    std::vector<Real> osc_window;         ///< [t0, t1] or empty (from the first rise) [s]
    bool osc_spatial{};                   ///< spatial noise at snapshot times
    bool osc_hydrostatic{};               ///< hydrostatic departure at snapshot times
    std::optional<Real> reference_t_max;  ///< end of the error window [s]

    std::string toml_text;  ///< the resolved case (every key, defaults filled) as TOML
    /// Problems the loader tolerated (reference files of a case folder that is gone); the apps
    /// print them.
    std::vector<std::string> warnings;

    /// Member-wise (a case printed by --print-case and loaded again must compare equal).
    bool operator==(const CaseConfig&) const = default;
};

/// Every key with a schema default at that default; the required keys (case.name, tank.length
/// and .height, particles.spacing, time.end) zero or empty, no water, gate or probes. For code
/// that builds a configuration by hand (tests); a case file gives the same through the loader.
CaseConfig default_config();

/// A probe with the schema defaults of probes.<name>.* (width, wall, method, source, the
/// reference scales), kind depth, no name.
ProbeConfig default_probe();

}  // namespace wcmps
