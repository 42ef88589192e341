// SPDX-License-Identifier: MIT
/// \file
/// \brief Signal processing for probe time series (method.md §6): zero-phase Butterworth
/// low-pass, centred moving average, total variation, Welch power spectral density.
///
/// All functions take uniformly sampled signals (sampling frequency fs [Hz]).
#pragma once

#include <vector>

namespace wcmps::signal {

/// Second-order section b0 + b1 z^-1 + b2 z^-2 over 1 + a1 z^-1 + a2 z^-2.
struct Biquad {
    double b0, b1, b2, a1, a2;
};

/// Digital Butterworth low-pass of even `order` with cut-off fc [Hz] at sampling fs [Hz], as
/// order/2 biquads (analogue prototype, frequency pre-warping, bilinear transform).
std::vector<Biquad> butterworth_lowpass(int order, double fc, double fs);

/// Causal filtering by the cascade, zero initial state.
std::vector<double> sosfilt(const std::vector<Biquad>& sos, const std::vector<double>& x);

/// Zero-phase filtering: forward then backward through the cascade (squared magnitude, no lag).
/// The signal is extended at both ends by odd reflection over 6 fs/fc samples (or the whole
/// signal if shorter) so that the start-up transients fall outside it.
std::vector<double> filtfilt(const std::vector<Biquad>& sos, const std::vector<double>& x,
                             double fs, double fc);

/// The zero-phase 4th-order Butterworth low-pass of method.md §6 (p-tilde).
std::vector<double> lowpass(const std::vector<double>& x, double fs, double fc, int order = 4);

/// Centred moving average over a window of `window` samples (shrinking at the ends).
std::vector<double> moving_average(const std::vector<double>& x, int window);

/// TV(x) = sum_k |x_{k+1} - x_k|.
double total_variation(const std::vector<double>& x);

/// One-sided Welch PSD: Hann window of `segment` samples, 50 % overlap, mean removed per
/// segment, density scaling (units of x^2 / Hz), frequencies k fs / segment.
struct Spectrum {
    std::vector<double> f;    ///< [Hz]
    std::vector<double> psd;  ///< [x^2/Hz]
};
Spectrum welch(const std::vector<double>& x, double fs, int segment);

/// Fraction of the spectral energy above fc: int_{f > fc} PSD / int PSD.
double high_frequency_fraction(const Spectrum& s, double fc);

}  // namespace wcmps::signal
