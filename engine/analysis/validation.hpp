// SPDX-License-Identifier: MIT
/// \file
/// \brief Errors of a run against its references (issue 3): measured time series (CSV) and the
/// analytic shallow-water solutions (engine/analysis/shallow_water.hpp), in SI units.
#pragma once

#include "engine/analysis/probes.hpp"
#include "engine/analysis/shallow_water.hpp"
#include "engine/io/series_csv.hpp"

#include <string>
#include <vector>

namespace wcmps::validation {

/// Errors of a simulated series (uniformly sampled, t_sim[0] = 0) against a reference, on the
/// reference points with 0 <= t <= t_max. The low-passed signal is the zero-phase 4th-order
/// Butterworth of the simulated series at `lowpass_hz`; peaks and arrivals use it.
struct SeriesError {
    int n = 0;                                  ///< reference points compared
    double t0 = 0, t1 = 0;                      ///< window actually covered [s]
    double rmse = 0;                            ///< raw signal [SI]
    double rmse_lowpass = 0;                    ///< low-passed signal [SI]
    double peak_ref = 0, t_peak_ref = 0;        ///< largest reference value in the window, its time
    double peak_sim = 0, t_peak_sim = 0;        ///< largest low-passed simulated value, its time
    double arrival_ref = -1, arrival_sim = -1;  ///< first crossing of 30 % of peak_ref [s]
    /// First peak: the largest value within [arrival_ref - 0.05 s, arrival_ref + 0.15 s] of the
    /// reference and of the low-passed simulation (the first impact on a pressure sensor).
    double first_peak_ref = 0, first_peak_sim = 0;
};
SeriesError compare_series(const std::vector<double>& t_sim, const std::vector<double>& v_sim,
                           const Series& ref, double t_max, double lowpass_hz);

/// Error of a front or bore position series against the analytic solution, sampled at every
/// simulated sample with 0 < t <= t_max [m].
SeriesError compare_front(const std::vector<double>& t_sim, const std::vector<double>& x_sim,
                          const shallow_water::DamBreak& d, double t_max);

/// Where the shallow-water solution is compared at time t (x window of a surface profile):
/// from the head of the rarefaction (or, once it has reflected from the back wall at x = 0, the
/// reflected wave, taken at speed c0 to stay on the safe side) to half the way to the dry-bed
/// front (0.8 of the way to a wet-bed bore), leaving out |x - x0| < h0 at the gate where the
/// flow is not hydrostatic.
struct Window {
    double x_lo, x_hi;  ///< [m]
    double gate_half;   ///< excluded half-width around x0 [m]
    bool contains(double x) const { return x >= x_lo && x <= x_hi && (x < gate_lo || x > gate_hi); }
    double gate_lo, gate_hi;
};
Window shallow_water_window(const shallow_water::DamBreak& d, double h0, double t);

/// RMSE of a surface profile (depth along x) against the analytic depth in the window.
struct ProfileError {
    double t = 0;
    int n = 0;
    double rmse = 0;  ///< [m] or [m/s]
    double x_lo = 0, x_hi = 0;
    bool valid = true;  ///< false if the window is empty (or the velocity gauge outside it)
};
ProfileError compare_surface(const Profile& p, const shallow_water::DamBreak& d, double h0,
                             double t);

/// RMSE of a velocity profile u(y) at x against the depth-averaged analytic u, on the layers
/// 2 l0 above the floor to 2 l0 below the top layer (the bed shear layer and the surface
/// excluded).
ProfileError compare_velocity(const Profile& p, double x, const shallow_water::DamBreak& d,
                              double h0, double t, double l0);

}  // namespace wcmps::validation
