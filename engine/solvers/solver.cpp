// SPDX-License-Identifier: MIT
#include "engine/solvers/solver.hpp"

#include "engine/solvers/iisph.hpp"
#include "engine/solvers/implicit_mps.hpp"
#include "engine/solvers/wcmps.hpp"

namespace wcmps {

std::unique_ptr<Solver> make_solver(const CaseConfig& cfg, Derived& d) {
    switch (cfg.method) {
        case Method::Mps:
            return std::make_unique<ImplicitMps>(cfg, d);
        case Method::Iisph:
            return std::make_unique<Iisph>(cfg, d);
        case Method::Wcmps:
            break;
    }
    return std::make_unique<Wcmps>(cfg, d);
}

}  // namespace wcmps
