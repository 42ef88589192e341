// SPDX-License-Identifier: MIT
#include "engine/case/schema.hpp"

#include "engine/case/config.hpp"

#include "case_presets_data.hpp"
#include <algorithm>
#include <array>
#include <sstream>
#include <string>
#include <vector>

namespace wcmps {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using T = KeyType;

// The allowed values of the keys that take a name: from their tables (case_config.hpp).
constexpr auto kEndKindNames = names_of(kEndKinds);
constexpr auto kGradientFormNames = names_of(kGradientForms);
constexpr auto kMethodNames = names_of(kMethods);
constexpr auto kPrecisionNames = names_of(kPrecisionChoices);
constexpr auto kPpeSourceNames = names_of(kPpeSources);
constexpr auto kPpeLaplacianNames = names_of(kPpeLaplacians);
constexpr auto kPreconditionerNames = names_of(kPreconditioners);
constexpr auto kErrorMeasureNames = names_of(kErrorMeasures);
constexpr auto kBoundaryVolumeNames = names_of(kBoundaryVolumes);
constexpr auto kPndModeNames = names_of(kPndModes);
constexpr auto kPndDiffusionCorrectionNames = names_of(kPndDiffusionCorrections);
constexpr auto kWallPressureNames = names_of(kWallPressures);
constexpr auto kViscosityPairNames = names_of(kViscosityPairs);
constexpr auto kProbeKindNames = names_of(kProbeKinds);
constexpr auto kWallSideNames = names_of(kWallSides);
constexpr auto kDepthMethodNames = names_of(kDepthMethods);
constexpr auto kPressureSourceNames = names_of(kPressureSources);
constexpr auto kSolidShapeNames = names_of(kSolidShapes);
constexpr auto kWaterShapeNames = names_of(kWaterShapes);
constexpr auto kSolidSideNames = names_of(kSolidSides);

// clang-format off
constexpr std::array kSchema{
    KeySpec{"case.name", T::Text, "", "", -kInf, kInf, false, {}, "short name of the case; the default output folder is out/<name>"},
    KeySpec{"case.description", T::Text, "", "\"\"", -kInf, kInf, false, {}, "one line describing the scene and its source"},

    KeySpec{"tank.length", T::Number, "m", "", 0, kInf, true, {}, "inner length of the tank; the left (back) wall is at x = 0"},
    KeySpec{"tank.height", T::Number, "m", "", 0, kInf, true, {}, "height of the side walls; the floor is at y = 0"},
    KeySpec{"tank.right", T::Text, "", "\"wall\"", -kInf, kInf, false, kEndKindNames, "right end: a wall, or an outflow that removes (and counts) the water leaving"},
    KeySpec{"tank.truncate", T::Boolean, "", "true", -kInf, kInf, false, {}, "cut the channel (and downstream water) beyond the reach of the front at time.end: model no more than the scene needs"},

    KeySpec{"water.*.shape", T::Text, "", "-", -kInf, kInf, false, kWaterShapeNames, "a body of water: box (the default: x_min, x_max, y_min, y_max, on its own lattice from its lower left corner), polygon (points) or fill (everything connected to the point seed below the still-water level: a reservoir behind a dam, a pool behind a sill); the last two on the tank's lattice. Lattice points inside a solid or closer than l0/2 to one are left out (method.md §7.3)"},
    KeySpec{"water.*.points", T::Points, "m", "-", -kInf, kInf, false, {}, "polygon water: its outline [[x, y], ...]"},
    KeySpec{"water.*.seed", T::Point, "m", "-", -kInf, kInf, false, {}, "fill water: a point [x, y] of the water, below the level and outside every solid"},
    KeySpec{"water.*.level", T::Number, "m", "-", 0, kInf, true, {}, "fill water: the still-water level (at most tank.height); the fill may not reach an outflow"},
    KeySpec{"water.*.x_min", T::Number, "m", "", 0, kInf, false, {}, "left edge of a rectangular water block. Blocks may touch (share an edge, e.g. a reservoir and a downstream layer) but not overlap: each is built on its own lattice, compressed for its own depth"},
    KeySpec{"water.*.x_max", T::Number, "m", "", 0, kInf, true, {}, "right edge of the block"},
    KeySpec{"water.*.y_min", T::Number, "m", "0.0", 0, kInf, false, {}, "bottom of the block"},
    KeySpec{"water.*.y_max", T::Number, "m", "", 0, kInf, true, {}, "top of the block (the still-water level). Every block is at least 4 particle spacings wide and high (the kernel radius re = 4 l0: below a free surface the two outer layers are free-surface particles), the tallest at least 8 high"},

    KeySpec{"solids.*.shape", T::Text, "", "", -kInf, kInf, false, kSolidShapeNames, "a solid of the scene besides the tank, named by its table (walls of wall and dummy particles along every face the water can reach, method.md §7): box (x_min, x_max, y_min, y_max), polygon (points, holes), circle (centre, radius), polyline (points, closed to the side close: a bed, a slope, a wall profile) or profile (a polyline read from the CSV file, the form a surveyed bed comes in). Each may be rotated (rotate, pivot) and shifted (offset), and combined with other solids (add, subtract)"},
    KeySpec{"solids.*.x_min", T::Number, "m", "-", -kInf, kInf, false, {}, "box: left edge (box solids only)"},
    KeySpec{"solids.*.x_max", T::Number, "m", "-", -kInf, kInf, false, {}, "box: right edge"},
    KeySpec{"solids.*.y_min", T::Number, "m", "-", -kInf, kInf, false, {}, "box: bottom edge"},
    KeySpec{"solids.*.y_max", T::Number, "m", "-", -kInf, kInf, false, {}, "box: top edge"},
    KeySpec{"solids.*.points", T::Points, "m", "-", -kInf, kInf, false, {}, "polygon: its outline [[x, y], ...] in either direction (closed automatically; it may not cross itself); polyline: the line, ordered along x when closed below or above, along y when closed left or right"},
    KeySpec{"solids.*.holes", T::PointLists, "m", "-", -kInf, kInf, false, {}, "polygon: holes [[[x, y], ...], ...], each inside the outline (water can enter a hole only if it is open to the outside)"},
    KeySpec{"solids.*.centre", T::Point, "m", "-", -kInf, kInf, false, {}, "circle: centre [x, y]"},
    KeySpec{"solids.*.radius", T::Number, "m", "-", 0, kInf, true, {}, "circle: radius (drawn as a polygon within l0 / 100 of the circle)"},
    KeySpec{"solids.*.file", T::Text, "", "-", -kInf, kInf, false, {}, "profile: CSV relative to the case folder, a header line (x_m,y_m) then rows x, y in metres with x increasing strictly (closed below or above) or y (closed left or right)"},
    KeySpec{"solids.*.close", T::Text, "", "-", -kInf, kInf, false, kSolidSideNames, "polyline and profile: the side of the line the solid fills, down to the floor's outer face (below, the default), up to the top of the side walls (above), or out to the outer face of the left or right wall"},
    KeySpec{"solids.*.rotate", T::Number, "deg", "-", -kInf, kInf, false, {}, "rotation of the drawn shape, counter-clockwise, about pivot"},
    KeySpec{"solids.*.pivot", T::Point, "m", "-", -kInf, kInf, false, {}, "centre of the rotation [x, y] (absent: the shape's centroid)"},
    KeySpec{"solids.*.offset", T::Point, "m", "-", -kInf, kInf, false, {}, "shift [dx, dy] applied after the rotation (e.g. to place a surveyed profile)"},
    KeySpec{"solids.*.moment_about", T::Point, "m", "-", -kInf, kInf, false, {}, "the point [x, y] the moment of the water's load on the solid is taken about (probes.csv <name>_Mz_Nm_per_m; absent: the solid's centroid)"},
    KeySpec{"solids.*.add", T::TextList, "", "-", -kInf, kInf, false, {}, "names of other solids united with this one into one body (they are parts of it, not bodies of their own)"},
    KeySpec{"solids.*.subtract", T::TextList, "", "-", -kInf, kInf, false, {}, "names of other solids cut out of this one (parts, not bodies of their own)"},
    KeySpec{"gate.x", T::Number, "m", "-", 0, kInf, true, {}, "upstream face of a vertical gate (wall + dummy particles); omit the [gate] table for none"},
    KeySpec{"gate.height", T::Number, "m", "-", 0, kInf, true, {}, "gate height above the floor"},
    KeySpec{"gate.lift_speed", T::Number, "m/s", "-", 0, kInf, false, {}, "upward speed of the gate while lifting"},
    KeySpec{"gate.instant", T::Boolean, "", "false", -kInf, kInf, false, {}, "remove the gate at once at lift_start instead of lifting it (the classical dam-break idealisation)"},
    KeySpec{"gate.lift_start", T::Number, "s", "0.0", 0, kInf, false, {}, "time at which the gate starts to lift"},

    KeySpec{"particles.hydrostatic", T::Boolean, "", "true", -kInf, kInf, false, {}, "compress each water block's lattice vertically so that its number density gives hydrostatic pressure at t = 0 (else the impulsive start rings at the column's acoustic frequency)"},
    KeySpec{"particles.spacing", T::Number, "m", "", 0, kInf, true, {}, "initial particle spacing l0 (square lattice)"},

    KeySpec{"physics.density", T::Number, "kg/m^3", "1000.0", 0, kInf, true, {}, "reference density rho0"},
    KeySpec{"physics.viscosity", T::Number, "m^2/s", "1.0e-6", 0, kInf, false, {}, "kinematic viscosity nu (laminar)"},
    KeySpec{"physics.gravity", T::Number, "m/s^2", "9.81", 0, kInf, false, {}, "gravitational acceleration, acting in -y"},

    KeySpec{"eos.sound_speed", T::Number, "m/s", "-", 0, kInf, true, {}, "artificial sound speed c0; when absent c0 = max(10 u_max, 10 sqrt(g H)) with u_max = 2 sqrt(g H) (method.md §1.8)"},
    KeySpec{"eos.gamma", T::Number, "1", "7.0", 1, kInf, false, {}, "Tait exponent gamma"},

    KeySpec{"mps.re", T::Number, "l0", "4.0", 2, 6, false, {}, "effective radius re of the (1 - r/re)^3 kernel, in units of l0"},
    KeySpec{"mps.beta", T::Number, "1", "0.97", 0, 1.2, true, {}, "free-surface threshold: n* < beta n0 gives a surface particle with p = 0"},
    KeySpec{"mps.gradient", T::Text, "", "\"cmps_i\"", -kInf, kInf, false, kGradientFormNames, "pressure-gradient form (method.md §1.4): cmps = p_i+p_j-p^_i-p^_j (Khayyer-Gotoh), cmps_i = p_i+p_j-2p^_i, plain = p_j-p_i, min = p_j-p^_i, symmetric = p_i+p_j, pnd = n_i p_j/n_j + n_j p_i/n_i"},
    KeySpec{"mps.theta", T::Number, "1", "1.0", 0, 1, false, {}, "pressure split: the corrector applies theta grad p^{n+1}, the predictor (1-theta) grad p^n"},
    KeySpec{"mps.clip_negative", T::Boolean, "", "true", -kInf, kInf, false, {}, "clip negative pressure to 0"},
    KeySpec{"mps.collision", T::Boolean, "", "true", -kInf, kInf, false, {}, "pair collision step for particles closer than collision_distance"},
    KeySpec{"mps.collision_distance", T::Number, "l0", "0.5", 0, 1, true, {}, "collision distance, in units of l0"},
    KeySpec{"mps.collision_restitution", T::Number, "1", "0.2", 0, 1, false, {}, "restitution coefficient of the collision step"},

    KeySpec{"solver.method", T::Text, "", "\"wcmps\"", -kInf, kInf, false, kMethodNames, "pressure solver on the same particles, walls, neighbour search and probes: wcmps (weakly compressible MPS, Tait equation of state, method.md §1), mps (implicit MPS, a pressure Poisson equation, method.md §3) or iisph (implicit incompressible SPH, method.md §5). The keys of [implicit_mps] and [iisph] act with their method only: a case may set them for each method it is run with (--set solver.method=...), and the resolved case lists them all"},
    KeySpec{"solver.precision", T::Text, "", "\"auto\"", -kInf, kInf, false, kPrecisionNames, "arithmetic of the heavy neighbour passes of WC-MPS (method.md §1.9): auto (single for solver.method = \"wcmps\" where the modelled tank's extent (after tank.truncate, with its wall layers) is at most 3,355 l0, double otherwise; the banner and summary.json's solver.precision say which and why), double, or single (the number density or density moments, the viscous and SPS pass and the pressure gradient in float, 16 pairs per AVX-512 vector, over float copies of their inputs with positions relative to the centre of the particles' bounding box: the whole step 1.36x faster at 10^5 particles on 2 threads; refused with the implicit solvers and beyond 3,355 l0); positions, velocities, the number densities, the continuity PND, the pressure and the clock stay double, and so do the sums once per particle"},
    KeySpec{"implicit_mps.source", T::Text, "", "\"pnd\"", -kInf, kInf, false, kPpeSourceNames, "source of the pressure Poisson equation (method.md §3.1, §3.3): pnd (Koshizuka-Oka), mixed (divergence plus gamma_r PND, Tanaka-Masunaga / Kondo-Koshizuka), hs (Khayyer-Gotoh 2009) or hs_ecs (hs plus the error-compensating source, Khayyer-Gotoh 2011)"},
    KeySpec{"implicit_mps.laplacian", T::Text, "", "\"standard\"", -kInf, kInf, false, kPpeLaplacianNames, "Laplacian of the Poisson equation: standard (2d/(lambda n0) sum w) or hl (Khayyer-Gotoh 2010, 3 re / r^3)"},
    KeySpec{"implicit_mps.re_density", T::Number, "l0", "3.1", 1, 4, true, {}, "effective radius of the weight (the cubic (1 - r/re)^3 of WC-MPS, finite at r = 0: a still tank holds hydrostatics for 20 s) for the number density, the gradient and the sources"},
    KeySpec{"implicit_mps.re_laplacian", T::Number, "l0", "3.1", 1, 6, true, {}, "effective radius of the weight of the Laplacian (Poisson equation and viscosity), at least implicit_mps.re_density"},
    KeySpec{"implicit_mps.tolerance", T::Number, "1", "1.0e-9", 0, 0.01, true, {}, "relative residual ||b - A p|| / ||b|| at which the conjugate-gradient solve stops (method.md §3.2: 1e-8 to 1e-10)"},
    KeySpec{"implicit_mps.max_iterations", T::Integer, "1", "1000", 1, 1000000, false, {}, "iteration cap of each solver attempt; a solve that does not reach the tolerance stops the run (kind solver)"},
    KeySpec{"implicit_mps.compressibility", T::Number, "1/Pa", "1.0e-7", 0, 1.0e-4, false, {}, "artificial compressibility alpha: alpha rho0/dt^2 is subtracted from the diagonal (Ikeda et al. 2001; 0 off)"},
    KeySpec{"implicit_mps.gamma_r", T::Number, "1", "0.01", 0, 1, false, {}, "relaxation of the PND part of the mixed source"},
    KeySpec{"implicit_mps.preconditioner", T::Text, "", "\"jacobi\"", -kInf, kInf, false, kPreconditionerNames, "preconditioner of the conjugate gradient: jacobi (diagonal; the default: on the Zhou case at l0 = 0.01 m the run takes 31 s against 52 s with ic, whose sequential factorisation costs more than the iterations it saves) or ic (incomplete Cholesky, ICCG)"},
    KeySpec{"iisph.eta", T::Number, "1", "1.0e-4", 0, 0.1, true, {}, "tolerated average density error of the relaxed Jacobi iteration, as a fraction of rho0 (SPlisHSPlasH's default 0.01 %; Ihmsen et al. 2014 use 0.1 %, with which a still tank here sloshes at up to 1.3 m/s: docs/notebook/2026-12-13-comparators.md)"},
    KeySpec{"iisph.error_measure", T::Text, "", "\"absolute\"", -kInf, kInf, false, kErrorMeasureNames, "stop measure of the Jacobi iteration over the particles with p > 0: absolute (mean of the absolute value of rho_i^pred - rho0) or signed (mean of rho_i^pred - rho0, Ihmsen et al. 2014, which lets expanded particles cancel compressed ones)"},
    KeySpec{"iisph.omega", T::Number, "1", "0.5", 0, 1, true, {}, "relaxation factor of the Jacobi iteration"},
    KeySpec{"iisph.xsph", T::Number, "1", "0.05", 0, 0.5, false, {}, "XSPH viscosity coefficient c of IISPH: each step du_i = -c sum_j (m/rho_j) (u_i - u_j) W_ij over the fluid neighbours (Schechter & Bridson 2012; SPlisHSPlasH's default for its IISPH scenes is 0.01)"},
    KeySpec{"iisph.warm_start", T::Number, "1", "0.5", 0, 1, false, {}, "initial guess of the Jacobi iteration, as a fraction of the previous step's pressure (Ihmsen et al. 2014: 0.5)"},
    KeySpec{"iisph.min_iterations", T::Integer, "1", "2", 1, 100000, false, {}, "iterations done at least"},
    KeySpec{"iisph.max_iterations", T::Integer, "1", "100", 1, 100000, false, {}, "iteration cap per step; a step that ends there with an average density error above 10 eta stops the run (kind solver)"},
    KeySpec{"iisph.retries", T::Integer, "1", "4", 0, 10, false, {}, "a step whose iteration ends at iisph.max_iterations with an average density error above 10 eta is redone with half the time step, up to this many times (0: stop at once); the following steps grow back to the CFL step by 1.25x each"},
    KeySpec{"iisph.boundary_volume", T::Text, "", "\"lattice\"", -kInf, kInf, false, kBoundaryVolumeNames, "volume V_b of the boundary particles (pseudo-mass rho0 V_b): lattice (m/rho0, for the multi-layer lattice walls of this engine) or akinci (1 / sum_b W_bk, Akinci et al. 2012, made for one layer)"},
    KeySpec{"iisph.smoothing_length", T::Number, "l0", "1.0", 0.5, 2, false, {}, "smoothing length h of the cubic spline (support 2h), in units of l0"},

    KeySpec{"walls.layers", T::Integer, "1", "0", 0, 12, false, {}, "wall layer + dummy layers; 0 derives the smallest count that covers re (at least 4: one wall and three dummy layers)"},

    KeySpec{"remedies.preset", T::Text, "", "\"quiet\"", -kInf, kInf, false, generated::kPresetChoices, "a tested combination of the remedies, the engine's default the quiet preset (docs/defaults.md: measured on every shipped case; none = plain WC-MPS): the file cases/presets/<name>.toml (embedded in the binaries), merged under the case file and --set (a key that is set wins; the resolved case lists every value it filled), for solver.method = wcmps only. quiet (docs/oscillations.md, 'The quiet preset') = remedies.pnd = continuity, pnd_walls = true, pnd_diffusion = 0.6, pnd_diffusion_walls = 1, shifting = 2, corrected_gradient = true, corrected_gradient_det_min = 0.9 and mps.gradient = symmetric: on the Zhou case (c0 = 35 m/s, l0 = 0.01 m, C = 0.25) 3.0x less wall-pressure noise than none, with smaller H1, H2, first-peak and pressure errors, for 1.14x the run time on 2 threads. The walls' two keys are filled only with the continuity PND and remedies.wall_pressure = eos"},
    KeySpec{"remedies.pnd", T::Text, "", "\"summation\"", -kInf, kInf, false, kPndModeNames, "fluid number density for the equation of state: summation over neighbours at r* (WC-MPS), or evolved by the continuity equation with diffusion (delta-MPS, method.md §4.2), at the exact kernel rate sum w'(r) (r_j - r_i).(u_j - u_i)/r, the time derivative of the summation (it stays with the particle positions); the free-surface rule keeps the summation"},
    KeySpec{"remedies.pnd_diffusion", T::Number, "1", "0.1", 0, 3, false, {}, "delta of the hydrostatic-corrected PND diffusion delta l0 c0 (2d/(lambda n0)) sum (n_j - n_i - n^H_ji) w_ij (continuity mode). Explicit: refused when delta C 2d l0^2/lambda > 1 (C = time.courant; delta up to 3.4 at the defaults)"},
    KeySpec{"remedies.pnd_diffusion_walls", T::Number, "1", "-", 0, 3, false, {}, "delta of the wall-layer particles' PND diffusion with remedies.pnd_walls = true (default: remedies.pnd_diffusion). The fluid's pair terms with wall neighbours keep the fluid's delta. The same stability bound as remedies.pnd_diffusion"},
    KeySpec{"remedies.pnd_diffusion_correction", T::Text, "", "\"hydrostatic\"", -kInf, kInf, false, kPndDiffusionCorrectionNames, "correction of the PND diffusion's pair term (continuity mode): hydrostatic = n_j - n_i - n^H_ji with the hydrostatic PND difference (Fourtakas et al. 2019), which also diffuses the smooth dynamic part of the pressure; gradient = n_j - n_i - (L_i + L_j).(r_j - r_i)/2 with L the renormalised gradient of the continuity PND (Antuono et al. 2010, method.md §4.1), which vanishes for every linear field and so acts on the noise only (one more neighbour pass, two with remedies.pnd_walls)"},
    KeySpec{"remedies.pnd_walls", T::Boolean, "", "false", -kInf, kInf, false, {}, "with remedies.pnd = continuity, the wall-layer particles also take their EOS density from a continuity PND (kernel rate plus the hydrostatic-corrected diffusion over fluid and wall neighbours), starting from their summation"},
    KeySpec{"remedies.wall_pressure", T::Text, "", "\"eos\"", -kInf, kInf, false, kWallPressureNames, "pressure of the wall-layer particles: eos = from their own number density; fluid = the Shepard mean of their fluid neighbours' pressures, hydrostatically corrected, p_w = sum w (p_f + rho0 g (y_f - y_w)) / sum w (Adami, Hu & Adams 2012, a wall at rest; 0 without fluid neighbours). A function of the current state: no memory, so the wall does not drag the bed flow as the continuity PND of remedies.pnd_walls does"},
    KeySpec{"remedies.pressure_smoothing", T::Number, "1", "0.0", 0, 1, false, {}, "pressure diffusion: p_i += kappa sum w (p_j - p_i + rho0 g (y_j - y_i)) / sum w over fluid and wall neighbours, for interior fluid and wall particles, every step (0 off, 1 the full Shepard mean; hydrostatic pressure is kept exactly)"},
    KeySpec{"remedies.artificial_viscosity", T::Number, "1", "0.0", 0, 1, false, {}, "alpha of an acoustic (Monaghan-type) viscosity alpha l0 c0 (2d/(lambda n0)) sum ((u_j - u_i).r_ij / r^2) r_ij w_ij in the predictor: damps the compression waves that ring after an impact (0 off)"},
    KeySpec{"remedies.shifting", T::Number, "1", "0.0", 0, 20, false, {}, "Fickian particle shifting dr = -A l0 |u| dt grad(n)/n0 (Skillen et al. 2013; A = 2 is usual; 0 off); normal component removed near the free surface"},
    KeySpec{"remedies.corrected_gradient", T::Boolean, "", "false", -kInf, kInf, false, {}, "pressure gradient times the corrective matrix [(1/n0) sum w r r^T / r^2]^-1 / d (first-order consistent; method.md §3.3), away from the free surface"},
    KeySpec{"remedies.corrected_gradient_det_min", T::Number, "1", "0.5", 0, 1, true, {}, "with remedies.corrected_gradient, only particles whose moment matrix M = (1/n0) sum w r r^T / r^2 has det M above this fraction of its lattice value 1/d^2 are corrected (the others keep the MPS gradient): near the free surface and in thin layers M is ill-conditioned, and M^-1 amplifies the gradient's noise there"},
    KeySpec{"remedies.artificial_viscosity_pairs", T::Text, "", "\"approaching\"", -kInf, kInf, false, kViscosityPairNames, "pairs the acoustic viscosity acts on: approaching (Monaghan's switch: compression only, a spreading surge is not slowed) or all (also separating pairs)"},
    KeySpec{"remedies.dpc", T::Number, "1", "0.0", 0, 1, false, {}, "lambda_c of the dynamic pair-wise collision (Jandaghian et al. 2021, method.md §4.4; 0.1-0.2 usual; 0 off): pairs closer than remedies.dpc_distance get a collision velocity when approaching and a background-pressure repulsion otherwise; replaces mps.collision"},
    KeySpec{"remedies.dpc_distance", T::Number, "l0", "0.85", 0, 1, true, {}, "reach of the dynamic pair-wise collision, in units of l0 (PolyMPS: 0.85; below the compressed lattice spacing, so that the repulsion does not carry the hydrostatic load)"},
    KeySpec{"remedies.bulk_viscosity", T::Number, "1", "0.0", 0, 2, false, {}, "alpha of a bulk-viscous pressure p -= alpha rho0 l0 c0 div(u) for interior fluid particles (linear von Neumann-Richtmyer artificial viscosity): damps the acoustic ringing after an impact without a shear viscosity (0 off)"},
    KeySpec{"sps.enabled", T::Boolean, "", "true", -kInf, kInf, false, {}, "sub-particle-scale (Smagorinsky) turbulence, method.md §2"},
    KeySpec{"sps.cs", T::Number, "1", "0.15", 0, 0.5, false, {}, "Smagorinsky constant Cs (nu_t = (Cs l0)^2 |S|)"},

    KeySpec{"time.end", T::Number, "s", "", 0, kInf, true, {}, "simulated end time"},
    KeySpec{"time.courant", T::Number, "1", "0.2", 0, 2, true, {}, "Courant number C: dt <= C l0 / u_max, and for WC-MPS also dt <= C l0 / c0 (stability limits of each method: docs/stability.md)"},
    KeySpec{"time.dt_max", T::Number, "s", "1.0e-3", 0, kInf, true, {}, "upper bound of the time step"},

    KeySpec{"output.snapshots", T::Boolean, "", "true", -kInf, kInf, false, {}, "write HDF5 particle snapshots (+ XDMF)"},
    KeySpec{"output.snapshot_interval", T::Number, "s", "0.05", 0, kInf, true, {}, "simulated time between snapshots"},
    KeySpec{"output.checkpoint_steps", T::Integer, "1", "0", 0, 1000000000, false, {}, "write checkpoint.h5 (the whole state, for --restart) every this many steps (0: off); one is written at the end, and on SIGINT or SIGTERM, in any case"},
    KeySpec{"output.checkpoint_wall_interval", T::Number, "s", "600.0", 0, kInf, false, {}, "also write checkpoint.h5 every this many seconds of wall time (0: off)"},
    KeySpec{"output.probe_interval", T::Number, "s", "2.0e-4", 1e-6, kInf, false, {}, "uniform sampling interval of probes.csv (linear interpolation between steps); at least 1e-6 s, the resolution of its t_s column (7 decimals)"},

    KeySpec{"limits.max_density_error", T::Number, "1", "0.2", 0, kInf, true, {}, "blow-up bound on max |n*/n0 - 1| over interior fluid particles"},
    KeySpec{"limits.max_memory", T::Number, "B", "-", 0, kInf, true, {}, "memory the run may use, in bytes (e.g. 8.0e9); the estimate of the peak memory (printed in the banner) must fit. Default: what the process may use (the least of MemAvailable, the cgroup's memory.max and the ulimits)"},
    KeySpec{"limits.max_lost_particles", T::Integer, "1", "0", 0, kInf, false, {}, "particles that may escape the tank (removed and reported) before the run stops"},

    KeySpec{"reference.t_max", T::Number, "s", "-", 0, kInf, true, {}, "errors against the references are computed on [0, t_max] (default: time.end)"},
    KeySpec{"reference.lowpass_hz", T::Number, "Hz", "20.0", 0, kInf, true, {}, "cut-off of the zero-phase low-pass applied to probe signals for the low-passed errors and for peaks"},
    KeySpec{"oscillation.cutoffs_hz", T::NumberList, "Hz", "[10.0, 50.0]", 0, kInf, false, {}, "cut-offs of the oscillation statistics of every wall_pressure probe (method.md §6: 10 Hz, and 50 Hz as a sensitivity check)"},
    KeySpec{"oscillation.window", T::NumberList, "s", "[]", 0, kInf, false, {}, "[t0, t1] of the oscillation statistics; empty: from the first rise of the low-passed signal above 0.1 rho0 g H to the end"},
    KeySpec{"oscillation.spatial", T::Boolean, "", "true", -kInf, kInf, false, {}, "spatial pressure noise against the Shepard average at every snapshot time"},
    KeySpec{"oscillation.hydrostatic", T::Boolean, "", "false", -kInf, kInf, false, {}, "RMS departure from rho0 g (H - y) at every snapshot time (still-tank cases; H = the water height)"},
    KeySpec{"reference.time_origin", T::Number, "s", "0.0", -kInf, kInf, false, {}, "release instant in the clock of the experimental series (subtracted from their time)"},

    KeySpec{"probes.*.kind", T::Text, "", "", -kInf, kInf, false, kProbeKindNames, "depth: water depth at x; wall_pressure: wall pressure over a sensor; front: surge-front position (dry bed); column_height: residual column height at a wall; bore: position of a bore on a wet bed (depth above threshold); surface_profile: water depth along x at the given times; velocity_profile: horizontal velocity along y at x at the given times"},
    KeySpec{"probes.*.times", T::NumberList, "s", "-", 0, kInf, false, {}, "times at which a profile is taken (the time step lands on them exactly)"},
    KeySpec{"probes.*.x_min", T::Number, "m", "-", 0, kInf, false, {}, "start of a surface profile (absent: 0)"},
    KeySpec{"probes.*.x_max", T::Number, "m", "-", 0, kInf, false, {}, "end of a surface profile (absent: the modelled tank length)"},
    KeySpec{"probes.*.threshold", T::Number, "m", "-", 0, kInf, true, {}, "depth that marks a bore (e.g. halfway between the downstream and the plateau depth)"},
    KeySpec{"probes.*.x", T::Number, "m", "-", -kInf, kInf, false, {}, "position of a depth gauge, or where a velocity profile is taken"},
    KeySpec{"probes.*.y", T::Number, "m", "-", -kInf, kInf, false, {}, "height of a wall-pressure sensor's centre above the floor (a sensor on the tank's left or right wall; with solid, at instead)"},
    KeySpec{"probes.*.solid", T::Text, "", "-", -kInf, kInf, false, {}, "a wall-pressure sensor on a body: the name of a solid of [solids], or tank or gate; its face is centred at the point of the body's wetted outline nearest to at, along the outline (the normal it uses is in summary.json)"},
    KeySpec{"probes.*.at", T::Point, "m", "-", -kInf, kInf, false, {}, "a wall-pressure sensor on a body: [x, y], within l0 of the body's wetted outline, snapped to it"},
    KeySpec{"probes.*.diameter", T::Number, "m", "-", 0, kInf, false, {}, "diameter of a wall-pressure sensor: the pressure is averaged over the part of its face on the wall (0: a point sensor)"},
    KeySpec{"probes.*.width", T::Number, "m", "0.0", 0, kInf, false, {}, "width of the strip a gauge reads (0: 4 l0): depth and column_height gauges count the water in it, bore and surface_profile probes bin the depth along x by it, a velocity_profile averages over it"},
    KeySpec{"probes.*.wall", T::Text, "", "\"right\"", -kInf, kInf, false, kWallSideNames, "wall of a wall_pressure sensor or of a column_height gauge"},
    KeySpec{"probes.*.method", T::Text, "", "\"volume\"", -kInf, kInf, false, kDepthMethodNames, "how a depth or column_height gauge reads the depth: volume = water area in the strip / width (the wetted length a wire gauge measures; counts water above air pockets); surface = top of the water column connected to the floor (stops at the first gap, e.g. the cavity under a plunging breaker)"},
    KeySpec{"probes.*.source", T::Text, "", "\"wall\"", -kInf, kInf, false, kPressureSourceNames, "what a wall-pressure sensor reads over its face: wall = the wall layer's pressure, interpolated linearly between its particles along the wall (the pressure the fluid feels from the wall; any diameter, a point too); fluid = the fluid's pressure interpolated onto points of the face (Shepard-normalised kernel sums over re with the hydrostatic correction of Adami et al. 2012), which reads a thin sheet of free-surface particles running up the wall as p = 0 (on the Zhou impact 330-450 Pa below wall)"},
    KeySpec{"probes.*.reference", T::Text, "", "\"\"", -kInf, kInf, false, {}, "CSV of the measured series, relative to the case folder (time-series kinds): a header line, then rows time, value (at least two, time increasing), read and checked at load; or \"shallow_water\": the Ritter (dry bed) or Stoker (wet bed) solution of the scene's dam break (front, bore and the profiles, which take no CSV)"},
    KeySpec{"probes.*.peer_file", T::Text, "", "\"\"", -kInf, kInf, false, {}, "file name of the same quantity computed by other solvers, in each folder of the case's peers/ (plotted beside ours; t in s and the value in SI units, checked at load as a reference CSV)"},
    KeySpec{"probes.*.reference_t_scale", T::Number, "s", "1.0", 0, kInf, true, {}, "seconds per unit of the CSV reference's time column"},
    KeySpec{"probes.*.reference_value_scale", T::Number, "", "1.0", -kInf, kInf, false, {}, "SI units per unit of the CSV reference's value column"},
};
// clang-format on

// The probe kinds by what they produce: a time series (a column of probes.csv, which a CSV
// reference and the peers' files are compared or plotted with) or a profile.
constexpr std::string_view kSeriesKinds = "depth|wall_pressure|front|column_height|bore";
constexpr std::string_view kAllKinds =
    "depth|wall_pressure|front|column_height|bore|surface_profile|velocity_profile";

// Who reads what (engine/probes.cpp, ProbeSet; the references in run.cpp, the peers in
// tools/plot_run.py): depth reads x, width, method; wall_pressure y, diameter, wall, source;
// front nothing; column_height wall, width, method; bore threshold, width (volume depth);
// surface_profile times, x_min, x_max, width; velocity_profile x, times, width.
// clang-format off
constexpr std::array kProbeKeyUses{
    ProbeKeyUse{"times", "surface_profile|velocity_profile", ""},
    ProbeKeyUse{"x_min", "", "surface_profile"},
    ProbeKeyUse{"x_max", "", "surface_profile"},
    ProbeKeyUse{"threshold", "bore", ""},
    ProbeKeyUse{"x", "depth|velocity_profile", ""},
    ProbeKeyUse{"y", "", "wall_pressure"},
    ProbeKeyUse{"solid", "", "wall_pressure"},
    ProbeKeyUse{"at", "", "wall_pressure"},
    ProbeKeyUse{"diameter", "wall_pressure", ""},
    ProbeKeyUse{"width", "", "depth|column_height|bore|surface_profile|velocity_profile"},
    ProbeKeyUse{"wall", "", "wall_pressure|column_height"},
    ProbeKeyUse{"method", "", "depth|column_height"},
    ProbeKeyUse{"source", "", "wall_pressure"},
    ProbeKeyUse{"reference", "", kAllKinds},
    ProbeKeyUse{"peer_file", "", kSeriesKinds},
    ProbeKeyUse{"reference_t_scale", "", kSeriesKinds, true},
    ProbeKeyUse{"reference_value_scale", "", kSeriesKinds, true},
};
// clang-format on

std::string type_name(KeyType t) {
    switch (t) {
        case KeyType::Number:
            return "number";
        case KeyType::Integer:
            return "integer";
        case KeyType::Boolean:
            return "bool";
        case KeyType::Text:
            return "string";
        case KeyType::NumberList:
            return "numbers";
        case KeyType::Point:
            return "[x, y]";
        case KeyType::Points:
            return "[[x, y], ...]";
        case KeyType::PointLists:
            return "[[[x, y], ...], ...]";
        case KeyType::TextList:
            return "strings";
    }
    return "?";
}

std::vector<std::string_view> split_kinds(std::string_view kinds) {
    std::vector<std::string_view> out;
    while (!kinds.empty()) {
        const std::size_t bar = kinds.find('|');
        out.push_back(kinds.substr(0, bar));
        if (bar == std::string_view::npos) break;
        kinds.remove_prefix(bar + 1);
    }
    return out;
}

/// The "allowed" column: choices, or the range of a number.
std::string allowed_of(const KeySpec& k) {
    if (!k.choices.empty()) {
        std::string allowed;
        for (const std::string_view c : k.choices)
            allowed += (allowed.empty() ? "" : ",") + std::string(c);
        return allowed;
    }
    if (k.type != KeyType::Number && k.type != KeyType::Integer && k.type != KeyType::NumberList)
        return "";
    std::ostringstream r;
    const bool lo = k.min > -kInf, hi = k.max < kInf;
    if (lo && hi)
        r << (k.min_open ? "(" : "[") << k.min << ", " << k.max << "]";
    else if (lo)
        r << (k.min_open ? "> " : ">= ") << k.min;
    else if (hi)
        r << "<= " << k.max;
    return r.str();
}

/// The "default" column: "required", "optional" (no default) or the default. For a probe key,
/// from kProbeKeyUses: the kinds that require it, or its default and the kinds that take it
/// (every other kind refuses it). `text`: for the terminal, "default X".
std::string default_of(const KeySpec& k, bool text) {
    const std::string_view prefix = "probes.*.";
    const ProbeKeyUse* use =
        k.path.starts_with(prefix) ? probe_key_use(k.path.substr(prefix.size())) : nullptr;
    const std::string def = k.def.empty()  ? std::string("required")
                            : k.def == "-" ? std::string("optional")
                                           : (text ? "default " : "") + std::string(k.def);
    if (!use) return def;
    std::string out;
    if (!use->required.empty()) out = "required for " + kind_list(use->required);
    if (!use->optional.empty()) {
        if (!out.empty()) out += "; ";
        out += def + " for " +
               (use->optional == kAllKinds ? std::string("every kind") : kind_list(use->optional));
    }
    if (use->csv_reference_only) out += ", with a CSV reference";
    return out;
}

/// Markdown table cell text: a '|' would end the cell (GitHub's tables split on it even inside
/// a code span), and outside a code span "<name" would open an HTML tag (a '<' before a letter;
/// "n* < beta" is text). In a code span nothing else is escaped: an entity such as &lt; would
/// show as written.
std::string md_cell(std::string_view s, bool code) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        const char next = i + 1 < s.size() ? s[i + 1] : ' ';
        if (c == '|')
            out += "\\|";
        else if (c == '<' && !code &&
                 ((next >= 'a' && next <= 'z') || (next >= 'A' && next <= 'Z') || next == '/' ||
                  next == '!' || next == '?'))
            out += "&lt;";
        else
            out += c;
    }
    return out;
}

/// A key path as the user writes it: `*` is a name they choose.
std::string display_path(std::string_view path) {
    std::string p(path);
    for (std::size_t i = p.find('*'); i != std::string::npos; i = p.find('*'))
        p.replace(i, 1, "<name>");
    return p;
}

/// `text` wrapped at `width` columns, each line indented by `indent` spaces.
std::string wrap(std::string_view text, std::size_t indent, std::size_t width) {
    std::string out, line;
    std::istringstream words{std::string(text)};
    for (std::string w; words >> w;) {
        if (!line.empty() && indent + line.size() + 1 + w.size() > width) {
            out += std::string(indent, ' ') + line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + w;
    }
    if (!line.empty()) out += std::string(indent, ' ') + line + "\n";
    return out;
}
}  // namespace

std::span<const KeySpec> case_schema() {
    return kSchema;
}

std::span<const ProbeKeyUse> probe_key_uses() {
    return kProbeKeyUses;
}

const ProbeKeyUse* probe_key_use(std::string_view key) {
    for (const ProbeKeyUse& u : kProbeKeyUses)
        if (u.key == key) return &u;
    return nullptr;
}

bool kind_in(std::string_view kinds, std::string_view kind) {
    const auto list = split_kinds(kinds);
    return std::find(list.begin(), list.end(), kind) != list.end();
}

std::string kind_list(std::string_view kinds) {
    const auto list = split_kinds(kinds);
    std::string out;
    for (std::size_t i = 0; i < list.size(); ++i)
        out += std::string(i == 0 ? "" : (i + 1 == list.size() ? " and " : ", ")) +
               std::string(list[i]);
    return out;
}

std::string schema_markdown() {
    std::ostringstream os;
    os << "| key | type | unit | default | allowed | meaning |\n";
    os << "|---|---|---|---|---|---|\n";
    for (const KeySpec& k : kSchema)
        os << "| `" << md_cell(display_path(k.path), true) << "` | " << type_name(k.type) << " | "
           << md_cell(k.unit, false) << " | " << md_cell(default_of(k, false), false) << " | "
           << md_cell(allowed_of(k), false) << " | " << md_cell(k.doc, false) << " |\n";
    return os.str();
}

std::string schema_text() {
    std::ostringstream os;
    os << "Case file keys. Units are SI; l0 is a multiple of particles.spacing; <name> is a\n"
          "name you choose ([water.column], [probes.H1]). Any key can be set on the command\n"
          "line with --set KEY=VALUE. The same table in Markdown (cases/README.md):\n"
          "--list-keys=markdown.\n";
    for (const KeySpec& k : kSchema) {
        os << "\n" << display_path(k.path) << "  (" << type_name(k.type);
        if (!k.unit.empty() && k.unit != "1") os << ", " << k.unit;
        os << ")\n";
        std::string line = default_of(k, true);
        std::string allowed = allowed_of(k);
        if (!k.choices.empty()) std::replace(allowed.begin(), allowed.end(), ',', ' ');
        if (!allowed.empty()) line += (k.choices.empty() ? "; range " : "; one of: ") + allowed;
        const std::string_view prefix = "probes.*.";
        if (k.path.starts_with(prefix))
            if (const ProbeKeyUse* use = probe_key_use(k.path.substr(prefix.size())))
                if (use->optional != kAllKinds) line += "; any other kind refuses it";
        os << wrap(line, 4, 100) << wrap(k.doc, 4, 100);
    }
    return os.str();
}

}  // namespace wcmps
