// SPDX-License-Identifier: MIT
/// \file
/// \brief Pressure-oscillation statistics (method.md §6), the measures of issue 4.
///
/// For a probe signal p(t) sampled uniformly at fs, on a window [t0, t1]:
///   noise RMS        sigma_n = sqrt(mean((p - p~)^2)) / (rho0 g H)
///                    p~: zero-phase 4th-order Butterworth low-pass at fc
///   HF fraction      E_hf = int_{f > fc} PSD / int PSD   (Welch, Hann, 50 % overlap)
///   TV ratio         TV(p) / TV(p~),  TV(x) = sum |x_{k+1} - x_k|   (1 for a smooth signal)
/// For a particle field, per frame:
///   spatial noise    sigma_s = RMS_i (p_i - p-bar_i) / (rho0 g H), p-bar the Shepard average
///                    sum_j p_j w_ij / sum_j w_ij over fluid neighbours (j = i included), on
///                    fluid particles that are not free-surface particles
///   hydrostatic      RMS_i (p_i - rho0 g (H - y_i)) / (rho0 g H), same particles.
#pragma once

#include "engine/cell_list.hpp"
#include "engine/particle_store.hpp"

#include <vector>

namespace wcmps::oscillation {

struct SignalStats {
    double fc_hz = 0;       ///< cut-off [Hz]
    double t0 = 0, t1 = 0;  ///< window [s]
    int samples = 0;
    double noise_rms = 0;    ///< sigma_n [1]
    double hf_fraction = 0;  ///< E_hf [1]
    double tv_ratio = 0;     ///< TV(p) / TV(p~) [1]
    double segment_s = 0;    ///< Welch segment length [s]
};

/// Statistics of p (uniform samples at fs, p[0] at t = 0) on [t0, t1]; `scale` = rho0 g H.
/// The low-pass runs on the whole signal (no edge effects in the window); the Welch segment is
/// the largest power of two not above half the window (at least 8 samples): three or more
/// overlapping segments, long enough that a strong low-frequency signal leaks little above fc.
SignalStats signal_stats(const std::vector<double>& p, double fs, double fc, double t0, double t1,
                         double scale);

/// Start of the default window: the first time the low-passed signal exceeds `fraction` of
/// rho0 g H (the first impact on a sensor), or -1 if it never does.
double first_rise(const std::vector<double>& p, double fs, double fc, double scale,
                  double fraction = 0.1);

/// Shepard average of p over fluid neighbours within re (the particle itself included, w = 1).
void shepard_pressure(const ParticleStore& s, const CellListView& cells, double re,
                      std::vector<double>& out);

/// sigma_s of the current particles (positions and pressures must be those the cell list was
/// built for); `scale` = rho0 g H.
double spatial_noise(const ParticleStore& s, const CellListView& cells, double re, double scale);

/// RMS departure from p = rho0 g (H - y) of the non-surface fluid particles with y < H - re
/// (below the layer where the free-surface rule sets p = 0), over `scale` = rho0 g H.
double hydrostatic_departure(const ParticleStore& s, double rho0_g, double H, double re,
                             double scale);

}  // namespace wcmps::oscillation
