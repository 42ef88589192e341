// SPDX-License-Identifier: MIT
#include "engine/analysis/validation.hpp"

#include "engine/analysis/signal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace wcmps::validation {

namespace {
double interp(const std::vector<double>& t, const std::vector<double>& v, double x) {
    if (x <= t.front()) return v.front();
    if (x >= t.back()) return v.back();
    const auto it = std::upper_bound(t.begin(), t.end(), x);
    const auto k = static_cast<std::size_t>(it - t.begin());
    const double a = (x - t[k - 1]) / (t[k] - t[k - 1]);
    return v[k - 1] + a * (v[k] - v[k - 1]);
}

double first_crossing(const std::vector<double>& t, const std::vector<double>& v, double level,
                      double t_max) {
    for (std::size_t k = 0; k < t.size() && t[k] <= t_max; ++k)
        if (v[k] >= level) {
            if (k == 0) return t[0];
            const double a = (level - v[k - 1]) / (v[k] - v[k - 1]);
            return t[k - 1] + a * (t[k] - t[k - 1]);
        }
    return -1;
}
}  // namespace

SeriesError compare_series(const std::vector<double>& t_sim, const std::vector<double>& v_sim,
                           const Series& ref, double t_max, double lowpass_hz) {
    SeriesError e;
    if (t_sim.size() < 2) return e;
    const double fs = 1 / (t_sim[1] - t_sim[0]);
    const double fc = std::min(lowpass_hz, 0.45 * fs);
    const std::vector<double> lp = signal::lowpass(v_sim, fs, fc);
    const double t_end = std::min(t_max, t_sim.back());
    double s2 = 0, s2lp = 0;
    e.t0 = std::numeric_limits<double>::infinity();
    e.peak_ref = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < ref.t.size(); ++k) {
        const double t = ref.t[k];
        if (t < 0 || t > t_end) continue;
        const double d = interp(t_sim, v_sim, t) - ref.v[k];
        const double dl = interp(t_sim, lp, t) - ref.v[k];
        s2 += d * d;
        s2lp += dl * dl;
        ++e.n;
        e.t0 = std::min(e.t0, t);
        e.t1 = std::max(e.t1, t);
        if (ref.v[k] > e.peak_ref) {
            e.peak_ref = ref.v[k];
            e.t_peak_ref = t;
        }
    }
    if (e.n == 0) {
        e.t0 = 0;
        e.peak_ref = 0;
        return e;
    }
    e.rmse = std::sqrt(s2 / e.n);
    e.rmse_lowpass = std::sqrt(s2lp / e.n);
    // Peaks and arrivals over the span the reference covers.
    const double t_span = std::min(t_end, e.t1);
    e.peak_sim = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < t_sim.size() && t_sim[k] <= t_span; ++k)
        if (lp[k] > e.peak_sim) {
            e.peak_sim = lp[k];
            e.t_peak_sim = t_sim[k];
        }
    const double level = 0.3 * e.peak_ref;
    e.arrival_ref = first_crossing(ref.t, ref.v, level, t_span);
    e.arrival_sim = first_crossing(t_sim, lp, level, t_span);
    if (e.arrival_ref >= 0) {
        const double a = e.arrival_ref - 0.05, b = e.arrival_ref + 0.15;
        for (std::size_t k = 0; k < ref.t.size(); ++k)
            if (ref.t[k] >= a && ref.t[k] <= b)
                e.first_peak_ref = std::max(e.first_peak_ref, ref.v[k]);
        for (std::size_t k = 0; k < t_sim.size(); ++k)
            if (t_sim[k] >= a && t_sim[k] <= b)
                e.first_peak_sim = std::max(e.first_peak_sim, lp[k]);
    }
    return e;
}

SeriesError compare_front(const std::vector<double>& t_sim, const std::vector<double>& x_sim,
                          const shallow_water::DamBreak& d, double t_max) {
    SeriesError e;
    double s2 = 0;
    for (std::size_t k = 0; k < t_sim.size() && t_sim[k] <= t_max; ++k) {
        if (t_sim[k] <= 0) continue;
        const double diff = x_sim[k] - d.front(t_sim[k]);
        s2 += diff * diff;
        if (e.n == 0) e.t0 = t_sim[k];
        e.t1 = t_sim[k];
        ++e.n;
    }
    if (e.n > 0) e.rmse = e.rmse_lowpass = std::sqrt(s2 / e.n);
    return e;
}

Window shallow_water_window(const shallow_water::DamBreak& d, double h0, double t) {
    Window w{};
    const double x0 = d.front(0.0), c0 = d.c0();
    w.x_lo = x0 - c0 * t;
    if (w.x_lo < 0) w.x_lo = c0 * (t - x0 / c0);  // reflected from the back wall
    const double reach = d.front(t) - x0;
    w.x_hi = x0 + (d.wet() ? 0.8 : 0.5) * reach;
    w.gate_half = h0;
    w.gate_lo = x0 - h0;
    w.gate_hi = x0 + h0;
    return w;
}

ProfileError compare_surface(const Profile& p, const shallow_water::DamBreak& d, double h0,
                             double t) {
    ProfileError e;
    e.t = t;
    const Window w = shallow_water_window(d, h0, t);
    e.x_lo = w.x_lo;
    e.x_hi = w.x_hi;
    double s2 = 0;
    for (std::size_t k = 0; k < p.coord.size(); ++k) {
        if (!w.contains(p.coord[k])) continue;
        const double diff = p.value[k] - d.at(p.coord[k], t).h;
        s2 += diff * diff;
        ++e.n;
    }
    e.valid = e.n > 0;
    e.rmse = e.n > 0 ? std::sqrt(s2 / e.n) : 0;
    return e;
}

ProfileError compare_velocity(const Profile& p, double x, const shallow_water::DamBreak& d,
                              double h0, double t, double l0) {
    ProfileError e;
    e.t = t;
    const Window w = shallow_water_window(d, h0, t);
    e.x_lo = e.x_hi = x;
    // The gauge 30 cm upstream of the gate lies in the gate zone |x - x0| < h0 for the deeper
    // reservoirs; the velocity there is still the depth average of the fan, so only the
    // rarefaction head and the reflected wave bound it.
    e.valid = x >= w.x_lo && x <= w.x_hi;
    if (p.coord.empty()) return e;
    const double top = p.coord.back();
    const double u = d.at(x, t).u;
    double s2 = 0;
    for (std::size_t k = 0; k < p.coord.size(); ++k) {
        if (p.coord[k] < 2 * l0 || p.coord[k] > top - 2 * l0) continue;
        s2 += (p.value[k] - u) * (p.value[k] - u);
        ++e.n;
    }
    e.rmse = e.n > 0 ? std::sqrt(s2 / e.n) : 0;
    e.valid = e.valid && e.n > 0;
    return e;
}

}  // namespace wcmps::validation
