// SPDX-License-Identifier: MIT
/// \file
/// \brief Typed case configuration (SI units) built from a validated case file.
///
/// The case file names only the scene and the numerical choices; everything the engine derives
/// (n0, lambda, dummy layers, c0 when absent, the time step) is computed in Simulation and
/// reported in the summary. The keys, units, defaults and ranges are in case_schema.hpp.
#pragma once

#include "engine/core/options.hpp"
#include "engine/core/types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace wcmps {

struct WaterBlock {
    std::string name;
    Real x_min, x_max, y_min, y_max;  ///< [m]
    bool operator==(const WaterBlock&) const = default;
};

enum class EndKind { Wall, Outflow };

/// How dummy particles get their pressure (method.md §1.7, §9).
enum class DummyPressure {
    Wall,  ///< that of their wall-layer parent plus the hydrostatic increment rho0 g (y_w - y)
    Eos,   ///< from their own number density by the equation of state
    None,  ///< zero
};

struct TankConfig {
    Real length = 0;  ///< inner length [m], left wall at x = 0
    Real height = 0;  ///< wall height [m], floor at y = 0
    EndKind right = EndKind::Wall;
    bool truncate = true;  ///< cut the channel where the water cannot reach before time.end
    bool operator==(const TankConfig&) const = default;
};

struct GateConfig {
    bool enabled = false;
    Real x = 0;            ///< upstream face of the gate [m]
    Real lift_speed = 0;   ///< upward speed once lifting [m/s]
    Real lift_start = 0;   ///< time the lift starts [s]
    Real height = 0;       ///< gate height [m]
    bool instant = false;  ///< removed at lift_start instead of lifted
    bool operator==(const GateConfig&) const = default;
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
enum class DepthMethod { Surface, Volume };
enum class WallSide { Left, Right };
/// What a wall_pressure sensor reads: the fluid's pressure interpolated onto its face (Fluid,
/// the default) or the mean of the wall-layer particles' own pressure on it (Wall, the sensor
/// before the interpolated one; probes.hpp).
enum class PressureSource { Wall, Fluid };

struct ProbeConfig {
    std::string name;
    ProbeKind kind = ProbeKind::Depth;
    Real x = 0;         ///< gauge position (depth) [m]
    Real y = 0;         ///< sensor centre height (wall_pressure) [m]
    Real diameter = 0;  ///< sensor diameter (wall_pressure) [m]
    Real width = 0;     ///< strip width for depth/column_height [m] (0: 4 l0)
    WallSide wall = WallSide::Right;
    DepthMethod method = DepthMethod::Volume;
    PressureSource source = PressureSource::Wall;
    std::string reference;           ///< experimental series (CSV, relative to the case folder)
    std::string peer_file;           ///< other solvers' series: <case_dir>/peers/*/<peer_file>
    Real reference_t_scale = 1;      ///< seconds per unit of the reference's time column
    Real reference_value_scale = 1;  ///< SI units per unit of the reference's value column
    std::vector<Real> times;         ///< profiles: sampling times [s]
    Real x_min = 0;                  ///< surface_profile: start [m]
    Real x_max = -1;                 ///< surface_profile: end [m] (< 0: tank end)
    Real threshold = 0;              ///< bore: depth marking the bore [m]
    bool is_profile() const {
        return kind == ProbeKind::SurfaceProfile || kind == ProbeKind::VelocityProfile;
    }
    bool operator==(const ProbeConfig&) const = default;
};

/// Pressure solver (key solver.method).
enum class Method { Wcmps, Mps, Iisph };
/// The method's name as the banner and summary.json write it.
constexpr const char* method_name(Method m) {
    switch (m) {
        case Method::Mps:
            return "implicit MPS";
        case Method::Iisph:
            return "IISPH";
        case Method::Wcmps:
            break;
    }
    return "WC-MPS";
}
/// Poisson-equation source and Laplacian of implicit MPS (method.md §3.1, §3.3).
enum class PpeSource { Pnd, Mixed, Hs, HsEcs };
enum class PpeLaplacian { Standard, Hl };

/// Keys mps.*: the MPS operators WC-MPS and implicit MPS share (method.md §1).
struct MpsConfig {
    Real re = 4.0;  ///< effective radius re / l0 [1]
    Real beta = 0.97;
    kernels::GradientForm gradient = kernels::GradientForm::CmpsI;
    Real theta = 1.0;
    bool clip_negative = true;
    bool collision = true;
    Real collision_distance = 0.5;  ///< in l0
    Real collision_restitution = 0.2;
    bool operator==(const MpsConfig&) const = default;
};

/// Keys walls.*.
struct WallsConfig {
    int layers = 0;  ///< 0: derived from re
    DummyPressure dummy_pressure = DummyPressure::Wall;
    bool operator==(const WallsConfig&) const = default;
};

/// Keys remedies.*: the pressure-oscillation remedies of WC-MPS (method.md §4), independent
/// switches.
struct RemediesConfig {
    bool pnd_continuity = false;          ///< evolve the fluid PND by the continuity equation
    Real pnd_diffusion = 0.1;             ///< delta of the PND diffusion (continuity mode) [1]
    Real pnd_diffusion_walls = 0.1;       ///< delta of the wall layer's PND diffusion [1]
    bool pnd_kernel_rate = true;          ///< continuity PND advanced by the exact kernel rate
    bool pnd_diffusion_gradient = false;  ///< diffusion corrected by the renormalised gradient
    bool pnd_walls = false;               ///< wall-layer particles on the continuity PND too
    bool wall_pressure_fluid = false;  ///< wall-layer pressure from the fluid (Adami et al. 2012)
    Real shifting = 0;                 ///< Fickian shifting coefficient A (0: off) [1]
    bool corrected_gradient = false;   ///< corrective-matrix pressure gradient
    Real corrected_gradient_det_min = 0.5;  ///< det M bound, in units of the lattice 1/d^2
    Real pressure_smoothing = 0;      ///< kappa of the hydrostatic-corrected Shepard smoothing
    Real artificial_viscosity = 0;    ///< alpha of the acoustic viscosity alpha l0 c0 [1]
    bool av_compressive_only = true;  ///< acoustic viscosity on approaching pairs only
    Real dpc = 0;                     ///< lambda_c of the dynamic pair-wise collision (0: off) [1]
    Real dpc_distance = 0.85;         ///< reach of the DPC, in l0
    Real bulk_viscosity = 0;          ///< alpha of the bulk-viscous pressure [1]
    bool operator==(const RemediesConfig&) const = default;
};

/// Keys implicit_mps.* (method.md §3).
struct ImplicitMpsConfig {
    PpeSource source = PpeSource::Pnd;
    PpeLaplacian laplacian = PpeLaplacian::Standard;
    bool cubic_weight = true;  ///< (1 - r/re)^3 instead of re/r - 1
    Real re_density = 3.1;     ///< in l0
    Real re_laplacian = 3.1;   ///< in l0
    Real tolerance = 1e-9;     ///< relative residual [1]
    int max_iterations = 1000;
    Real compressibility = 1e-7;  ///< alpha [1/Pa]
    Real gamma_r = 0.01;
    bool incomplete_cholesky = false;
    bool operator==(const ImplicitMpsConfig&) const = default;
};

/// Keys iisph.* (method.md §5).
struct IisphConfig {
    Real eta = 1e-4;             ///< average density error tolerated [1]
    bool absolute_error = true;  ///< stop on the mean |error| (else the signed mean)
    Real omega = 0.5;
    Real xsph = 0.05;       ///< XSPH viscosity coefficient c [1]
    Real warm_start = 0.5;  ///< Jacobi initial guess, fraction of p(t - dt) [1]
    int min_iterations = 2;
    int max_iterations = 100;
    int retries = 4;             ///< halvings of dt for a step whose iteration stalls at the cap
    Real h = 1.0;                ///< smoothing length, in l0
    bool lattice_volume = true;  ///< boundary volume m/rho0 (else Akinci 1/sum W)
    bool operator==(const IisphConfig&) const = default;
};

/// Keys sps.* (method.md §2).
struct SpsConfig {
    bool enabled = true;
    Real cs = 0.15;
    bool nut_gradient_all = false;  ///< grad nu_t over all neighbours (walls' nu_t = 0)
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

    Real spacing = 0;              ///< l0 [m]
    bool hydrostatic_init = true;  ///< compress the initial lattice to hydrostatic density
    Real rho0 = 1000;              ///< [kg/m^3]
    Real nu = 1e-6;                ///< kinematic viscosity [m^2/s]
    Real g = 9.81;                 ///< gravity (acts in -y) [m/s^2]

    std::optional<Real> sound_speed;  ///< c0 [m/s]; derived when absent
    Real gamma = 7;

    MpsConfig mps;
    WallsConfig walls;
    RemediesConfig remedies;
    Method method = Method::Wcmps;
    ImplicitMpsConfig implicit_mps;
    IisphConfig iisph;
    SpsConfig sps;

    Real t_end = 1;
    Real courant = 0.2;
    Real dt_max = 1e-3;

    Real snapshot_interval = 0.05;
    Real probe_interval = 2e-4;
    bool snapshots = true;
    long checkpoint_steps = 0;            ///< steps between checkpoints (0: off)
    Real checkpoint_wall_interval = 600;  ///< wall time between checkpoints [s] (0: off)

    std::optional<Real> max_memory;  ///< memory the run may use [B] (default: what is available)
    Real max_density_error = 0.2;
    int max_lost_particles = 0;

    std::vector<ProbeConfig> probes;
    Real reference_time_origin = 0;       ///< time of release in the references' clock [s]
    Real reference_lowpass_hz = 20;       ///< low-pass cut-off for the filtered errors [Hz]
    std::vector<Real> osc_cutoffs_hz;     ///< oscillation statistics cut-offs [Hz]
    std::vector<Real> osc_window;         ///< [t0, t1] or empty (from the first rise) [s]
    bool osc_spatial = true;              ///< spatial noise at snapshot times
    bool osc_hydrostatic = false;         ///< hydrostatic departure at snapshot times
    std::optional<Real> reference_t_max;  ///< end of the error window [s]

    std::string toml_text;  ///< the resolved case (every key, defaults filled) as TOML
    /// Problems the loader tolerated (reference files of a case folder that is gone); the apps
    /// print them.
    std::vector<std::string> warnings;

    /// Member-wise (a case printed by --print-case and loaded again must compare equal).
    bool operator==(const CaseConfig&) const = default;
};

}  // namespace wcmps
