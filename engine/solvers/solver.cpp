// SPDX-License-Identifier: MIT
#include "engine/solvers/solver.hpp"

#include "engine/solvers/iisph.hpp"
#include "engine/solvers/implicit_mps.hpp"
#include "engine/solvers/wcmps.hpp"

namespace wcmps {

void set_lattice_constants(Derived& d, Real re, const kernels::LatticeConstants& density,
                           const kernels::LatticeConstants& laplacian) {
    d.re = re;
    d.n0 = density.n0;
    d.lambda = laplacian.lambda;
    d.lattice_neighbours = density.neighbours;
    d.grad_coef = kDim / d.n0;
    d.n0_lap = laplacian.n0;
    d.lap_coef = 2 * kDim / (laplacian.lambda * laplacian.n0);
}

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
