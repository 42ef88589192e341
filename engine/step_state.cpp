// SPDX-License-Identifier: MIT
#include "engine/step_state.hpp"

#include "engine/scene/water.hpp"
#include "engine/stop.hpp"
#include "kernels/kinds.hpp"

#include <algorithm>
#include <sstream>

namespace wcmps {

void StepState::sort_cells(const Real* x, const Real* y, bool all_fields) {
    const BinResult r = cells.sort_and_build(grid, store, x, y, all_fields);
    if (!r.outside.empty()) {
        // Simulation::check_state() removes escaping fluid before this can happen; only a NaN
        // or a particle moved out of the grid within one step lands here.
        const Index i = r.outside.front();
        Failure f;
        f.kind = "escape";
        f.t = t;
        f.step = steps;
        f.id = store.data(IntField::Id)[i];
        f.x = x[i];
        f.y = y[i];
        std::ostringstream os;
        os << "particle " << f.id << " left the domain at t = " << t << " s (step " << steps
           << ") at (" << f.x << ", " << f.y << ") m";
        f.message = os.str();
        throw SimulationFailure(f);
    }
    // The kinds as Real for the neighbour kernels, in the new order (kernels/kinds.hpp).
    kernels::kinds_as_real(store.size(), store.data(IntField::Kind), store.data(RealField::KindR));
}

void StepState::resort_if_moved(Real disp2, RealField fx, RealField fy) {
    if (4 * disp2 > d.skin * d.skin) {
        // Particles moved more than skin/2 since the sort at r^n: the cell list no longer
        // covers re at the positions (fx, fy) (r* after the predictor, r^{n+1} after the
        // corrector). Re-sort at them, every field along.
        sort_cells(store.data(fx), store.data(fy), true);
        ++resorts;
    }
}

void StepState::poll(const char* where) const {
    if (interruptible) poll_stop(where);
}

void StepState::raise_failure(const std::string& kind, Index i, const std::string& what,
                              const std::string& hint) const {
    Failure f;
    f.kind = kind;
    f.t = t;
    f.step = steps;
    if (i >= 0) {
        f.id = store.data(IntField::Id)[i];
        f.x = store.data(RealField::X)[i];
        f.y = store.data(RealField::Y)[i];
    }
    std::ostringstream os;
    os << what << " at t = " << t << " s (step " << steps << ")";
    if (i >= 0) os << ", particle " << f.id << " at (" << f.x << ", " << f.y << ") m";
    if (!hint.empty()) os << "; " << hint;
    f.message = os.str();
    throw SimulationFailure(f);
}

Real StepState::gate_velocity(Real time) const {
    if (!cfg.gate.enabled || cfg.gate.instant) return 0;
    return time >= cfg.gate.lift_start ? cfg.gate.lift_speed : Real(0);
}

Real StepState::water_top(Real x, Real y) const {
    Real top = y;
    for (const WaterBlock& b : cfg.water)
        if (x >= b.x_min && x <= b.x_max && y >= b.y_min && y <= b.y_max + d.l0)
            top = std::max(top, scene::water_surface(b, x));
    return top;
}

}  // namespace wcmps
