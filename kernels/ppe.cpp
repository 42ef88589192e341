// SPDX-License-Identifier: MIT
#include "kernels/ppe.hpp"

#include "kernels/weight.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace wcmps::kernels::ppe {

namespace {

/// Laplacian pair coefficient c(r_ij) [1/m^2] (method.md §0 Laplacian; §3.3 HL).
template <Laplacian L, class Weight>
inline Real laplacian_coefficient(const Weight& w, Real r2, Real a) {
    if constexpr (L == Laplacian::Standard) {
        return a * w.masked(r2);  // a = 2d/(lambda n0)
    } else {
        return a * hl_coefficient(w, r2);  // a = 1/n0
    }
}

/// First row of thread t's block when nrows rows are split over nt threads.
inline Index block_begin(Index nrows, int t, int nt) {
    return static_cast<Index>(static_cast<long long>(nrows) * t / nt);
}

/// Adds candidate j's velocity term to the source's sums of row i (r_ij = (dx, dy), r2 = |r_ij|^2,
/// du, dv = u*_j - u*_i): div for the mixed source, dndt for the HS sources.
template <Source S, class Weight>
inline __attribute__((always_inline)) void add_velocity_term(const Weight& w_src, Real src_re2,
                                                             Real dx, Real dy, Real r2, Real du,
                                                             Real dv, Real& div, Real& dndt) {
    // r_ij.u_ij with r_ij = r_j - r_i, u_ij = u*_j - u*_i [m^2/s]; all kinds, as in n* (dummies
    // carry the wall velocity).
    const Real ru = dx * du + dy * dv;
    if constexpr (S == Source::Mixed) {
        const bool in = (r2 > Real(0)) & (r2 < src_re2);
        div += w_src.masked(r2) / (in ? r2 : src_re2) * ru;
    } else {
        dndt += w_src.masked_dw_over_r(r2) * ru;
    }
}

/// Adds candidate j (kind kind_j, at r2 = |r_ij|^2 and dy = y_j - y_i) to the Laplacian of
/// row r: to the diagonal sum, as the entry -c of its own row rj = row_of[j] if it has one, or,
/// for a dummy, to the known part.
template <Laplacian L, class Weight>
inline __attribute__((always_inline)) void add_laplacian_term(const Weight& w_lap, Real a, Real r2,
                                                              Real dy, std::int32_t kind_j,
                                                              const Index* WCMPS_RESTRICT row_of,
                                                              Index j, bool hydro, Real rho_g,
                                                              Real& diag, Real& known,
                                                              System::Block& blk) {
    // Dummies are not unknowns (method.md §3.2). With dummy_gravity > 0 they enter the Laplacian
    // with the pressure p_d = p_i + rho0 g (y_i - y_d), hydrostatic from i: c (p_d - p_i) is
    // known and moves to the right-hand side (PolyMPS), so the matrix stays symmetric.
    if (kind_j == kDummy) {
        if (hydro) known -= laplacian_coefficient<L>(w_lap, r2, a) * rho_g * dy;
        return;
    }
    const Real c = laplacian_coefficient<L>(w_lap, r2, a);
    if (c == Real(0)) return;  // r_ij >= re of the Laplacian (or r = 0)
    diag += c;                 // all fluid and wall neighbours
    const Index rj = row_of[j];
    if (rj >= 0) {  // (-A)_ij = -c; a Dirichlet neighbour (p = 0) drops out
        blk.cols.push_back(rj);
        blk.vals.push_back(-c);
    }
}

/// The slot of a row's diagonal entry before it is found.
constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

/// Sets the diagonal entry of row r, whose columns start at start in blk, to value: at slot, or,
/// when the particle was not in its own stencil (slot == kNoSlot: not for a valid cell list),
/// inserted into its place among the row's columns.
inline void set_diagonal(System::Block& blk, std::size_t start, std::size_t slot, Index r,
                         Real value) {
    if (slot == kNoSlot) {
        const auto first = blk.cols.begin() + static_cast<std::ptrdiff_t>(start);
        const auto pos = std::upper_bound(first, blk.cols.end(), r);
        slot = static_cast<std::size_t>(pos - blk.cols.begin());
        blk.cols.insert(pos, r);
        blk.vals.insert(blk.vals.begin() + static_cast<std::ptrdiff_t>(slot), Real(0));
    }
    blk.vals[slot] = value;
}

/// The constants of the source b_i (method.md §3.1 item 3, §3.3).
struct SourceCoefficients {
    Real rho_dt2;     ///< rho0/dt^2 [kg/(m^3 s^2)]
    Real rho_dt;      ///< rho0/dt [kg/(m^3 s)]
    Real div_coef;    ///< d/n0 of the MPS divergence (method.md §0)
    Real gamma_r;     ///< relaxation of the PND part of the mixed source
    Real dt_over_n0;  ///< beta_i = (dt/n0) Dn/Dt (method.md §3.3)
};

/// Source b_i [Pa/m^2] (method.md §3.1 item 3, §3.3) of a row whose particle has the relative
/// number density deviation alpha_i = (n*_i - n0)/n0 and the sums div and dndt.
template <Source S>
inline __attribute__((always_inline)) Real source(const SourceCoefficients& k, Real alpha_i,
                                                  Real div, Real dndt) {
    Real b;
    if constexpr (S == Source::Pnd) {
        b = -k.rho_dt2 * alpha_i;
    } else if constexpr (S == Source::Mixed) {
        b = k.rho_dt * (k.div_coef * div) - k.gamma_r * k.rho_dt2 * alpha_i;
    } else if constexpr (S == Source::HS) {
        // -(rho0/(n0 dt)) Dn/Dt = (rho0/(n0 dt)) sum_j (re/r^3) r_ij.u_ij for w = re/r - 1.
        b = -k.rho_dt2 * (k.dt_over_n0 * dndt);
    } else {
        // HS + ECS; see the comment at Source::HS_ECS on the grouping and the sign.
        const Real beta_i = k.dt_over_n0 * dndt;
        b = -k.rho_dt2 * beta_i -
            k.rho_dt2 * (std::abs(alpha_i) * beta_i + std::abs(beta_i) * alpha_i);
    }
    return b;
}

/// The scale a of the Laplacian pair coefficient (laplacian_coefficient).
template <Laplacian L>
Real laplacian_scale(const Params& prm) {
    // Standard: a = 2d/(lambda n0) [1/m^2] (method.md §3.2); HL: a = 1/n0 [1] (method.md §3.3).
    return (L == Laplacian::Standard) ? Real(2 * kDim) / (prm.lambda_lap * prm.n0_lap)
                                      : Real(1) / prm.n0_lap;
}

/// One pass over the unknown rows: each thread appends the entries of its own contiguous block
/// of rows to its buffer (gather form: row r reads its neighbours and writes only row r), in
/// ascending column order, and writes row_nnz[r] and rhs[r].
template <Laplacian L, Source S, class Weight>
void assemble_rows(const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                   const Real* WCMPS_RESTRICT u, const Real* WCMPS_RESTRICT v,
                   const Real* WCMPS_RESTRICT nd, const std::int32_t* WCMPS_RESTRICT kind,
                   const CellListView& cells, const Weight& w_lap, const Weight& w_src,
                   const Params& prm, System& sys, int& used_threads) {
    constexpr bool kVelocity = S != Source::Pnd;
    const Index nrows = sys.rows();
    const Index* WCMPS_RESTRICT row_of = sys.row_of.data();
    const Index* WCMPS_RESTRICT particle_of_row = sys.particle_of_row.data();
    Real* WCMPS_RESTRICT rhs = sys.rhs.data();
    Index* WCMPS_RESTRICT row_nnz = sys.row_nnz.data();
    System::Block* blocks = sys.blocks.data();
    const int max_blocks = static_cast<int>(sys.blocks.size());
    const Real a = laplacian_scale<L>(prm);
    const Real rho_dt2 = prm.rho0 / (prm.dt * prm.dt);  // rho0/dt^2 [kg/(m^3 s^2)]
    // Weak compressibility alpha rho0/dt^2, subtracted from A_ii (method.md §3.2) [1/m^2].
    const Real shift = prm.alpha * rho_dt2;
    const Real n0 = prm.n0;
    const Real inv_n0 = Real(1) / prm.n0;
    const SourceCoefficients src{rho_dt2, prm.rho0 / prm.dt, Real(kDim) * inv_n0, prm.gamma_r,
                                 prm.dt * inv_n0};
    const Real src_re2 = w_src.re2;
    const bool hydro = prm.dummy_gravity > 0;
    const Real rho_g = prm.rho0 * prm.dummy_gravity;  // [Pa/m]
    int used = 1;

#pragma omp parallel default(none)                                                               \
    firstprivate(x, y, u, v, nd, kind, cells, w_lap, w_src, nrows, row_of, particle_of_row, rhs, \
                 row_nnz, blocks, max_blocks, a, shift, n0, inv_n0, src, src_re2, hydro, rho_g)  \
        shared(used) num_threads(max_blocks)
    {
        const int nt = omp_get_num_threads();
        const int t = omp_get_thread_num();
#pragma omp single
        used = nt;
        System::Block& blk = blocks[t];
        blk.cols.clear();
        blk.vals.clear();
        const Index r0 = block_begin(nrows, t, nt), r1 = block_begin(nrows, t + 1, nt);
        for (Index r = r0; r < r1; ++r) {
            const Index i = particle_of_row[r];
            const Real xi = x[i], yi = y[i];
            const Real ui = kVelocity ? u[i] : Real(0), vi = kVelocity ? v[i] : Real(0);
            const std::size_t start = blk.cols.size();
            std::size_t slot = kNoSlot;
            Real diag = 0;   // sum_j c(r_ij) over fluid and wall-layer neighbours [1/m^2]
            Real div = 0;    // sum_j (u_j - u_i).r_ij w_ij / r_ij^2 [1/s]
            Real dndt = 0;   // Dn_i/Dt = sum_j w'(r_ij)/r_ij r_ij.u_ij [1/s]
            Real known = 0;  // Laplacian part of the dummies (dummy_gravity) [Pa/m^2]
            // Candidates in ascending index order (ranges ascending and disjoint); row_of
            // is ascending in the particle index, so the columns come out sorted.
            for (const IndexRange rg : cells.stencil(i)) {
                for (Index j = rg.begin; j < rg.end; ++j) {
                    if (j == i) {  // the diagonal, filled in after the sum
                        slot = blk.cols.size();
                        blk.cols.push_back(r);
                        blk.vals.push_back(0);
                        continue;
                    }
                    const Real dx = x[j] - xi, dy = y[j] - yi;
                    const Real r2 = dx * dx + dy * dy;
                    if constexpr (kVelocity)
                        add_velocity_term<S>(w_src, src_re2, dx, dy, r2, u[j] - ui, v[j] - vi, div,
                                             dndt);
                    add_laplacian_term<L>(w_lap, a, r2, dy, kind[j], row_of, j, hydro, rho_g, diag,
                                          known, blk);
                }
            }
            // (-A)_ii = sum_j c(r_ij) + alpha rho0/dt^2 (method.md §3.2).
            set_diagonal(blk, start, slot, r, diag + shift);
            row_nnz[r] = static_cast<Index>(blk.cols.size() - start);
            // Source b_i [Pa/m^2] (method.md §3.1 item 3, §3.3).
            const Real alpha_i = (nd[i] - n0) * inv_n0;  // (n*_i - n0)/n0
            // A p = b - known, stored as (-A) p = -b + known.
            rhs[r] = -source<S>(src, alpha_i, div, dndt) + known;
        }
    }
    used_threads = used;
}

template <class Weight>
void dispatch(const Real* x, const Real* y, const Real* u, const Real* v, const Real* nd,
              const std::int32_t* kind, const CellListView& cells, const Weight& w_lap,
              const Weight& w_src, const Params& prm, System& sys, int& used) {
#define WCMPS_PPE_CASE(LAP, SRC)                                                                   \
    if (prm.laplacian == Laplacian::LAP && prm.source == Source::SRC) {                            \
        assemble_rows<Laplacian::LAP, Source::SRC>(x, y, u, v, nd, kind, cells, w_lap, w_src, prm, \
                                                   sys, used);                                     \
        return;                                                                                    \
    }
    WCMPS_PPE_CASE(Standard, Pnd)
    WCMPS_PPE_CASE(Standard, Mixed)
    WCMPS_PPE_CASE(Standard, HS)
    WCMPS_PPE_CASE(Standard, HS_ECS)
    WCMPS_PPE_CASE(HL, Pnd)
    WCMPS_PPE_CASE(HL, Mixed)
    WCMPS_PPE_CASE(HL, HS)
    WCMPS_PPE_CASE(HL, HS_ECS)
#undef WCMPS_PPE_CASE
    throw std::invalid_argument("ppe::assemble: unknown Laplacian or Source");
}

void check(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("ppe::assemble: ") + what);
}

}  // namespace

template <class Weight>
void assemble(Index n, const Real* x, const Real* y, const Real* u, const Real* v, const Real* nd,
              const std::int32_t* kind, const std::int32_t* surface, const CellListView& cells,
              const Weight& w_lap, const Weight& w_src, const Params& prm, System& sys) {
    check(prm.dt > 0, "dt must be > 0");
    check(prm.rho0 > 0, "rho0 must be > 0");
    check(prm.n0 > 0, "n0 must be > 0");
    check(prm.n0_lap > 0, "n0_lap must be > 0");
    check(prm.laplacian != Laplacian::Standard || prm.lambda_lap > 0, "lambda_lap must be > 0");
    check(prm.alpha >= 0, "alpha must be >= 0");
    check(prm.source == Source::Pnd || (u != nullptr && v != nullptr),
          "the Mixed, HS and HS_ECS sources need the velocities u*, v*");

    // Unknowns: fluid and wall-layer particles that are not free-surface (method.md §3.2),
    // compacted in particle order.
    sys.row_of.resize(static_cast<std::size_t>(n));
    sys.particle_of_row.clear();
    for (Index i = 0; i < n; ++i) {
        const bool unknown = (kind[i] == kFluid || kind[i] == kWall) && surface[i] == 0;
        sys.row_of[static_cast<std::size_t>(i)] = unknown ? sys.rows() : Index(-1);
        if (unknown) sys.particle_of_row.push_back(i);
    }
    const Index nrows = sys.rows();
    sys.rhs.resize(nrows);
    sys.row_nnz.resize(static_cast<std::size_t>(nrows));
    sys.blocks.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));

    int used = 1;
    dispatch(x, y, u, v, nd, kind, cells, w_lap, w_src, prm, sys, used);

    // Concatenate the blocks in row order into the CSR arrays of -A.
    Matrix& m = sys.matrix;
    m.resize(nrows, nrows);  // compressed, outer index zeroed
    Index* outer = m.outerIndexPtr();
    long long nnz = 0;
    for (Index r = 0; r < nrows; ++r) {
        outer[r] = static_cast<Index>(nnz);
        nnz += sys.row_nnz[static_cast<std::size_t>(r)];
    }
    if (nnz > std::numeric_limits<Index>::max())
        throw std::length_error("ppe::assemble: more non-zeros than Index can count");
    outer[nrows] = static_cast<Index>(nnz);
    m.resizeNonZeros(static_cast<Index>(nnz));
    Index* inner = m.innerIndexPtr();
    Real* values = m.valuePtr();
    const System::Block* blocks = sys.blocks.data();
#pragma omp parallel for default(none) firstprivate(used, nrows, outer, inner, values, blocks) \
    schedule(static)
    for (int t = 0; t < used; ++t) {
        const Index off = outer[block_begin(nrows, t, used)];
        std::copy(blocks[t].cols.begin(), blocks[t].cols.end(), inner + off);
        std::copy(blocks[t].vals.begin(), blocks[t].vals.end(), values + off);
    }
}

void gather_guess(const System& sys, const Real* p, Vector& guess) {
    guess.resize(sys.rows());
    for (Index r = 0; r < sys.rows(); ++r)
        guess(r) = p[sys.particle_of_row[static_cast<std::size_t>(r)]];
}

void scatter_solution(const System& sys, const Vector& sol, Index n, const std::int32_t* kind,
                      bool clip_negative, Real* p) {
    if (static_cast<std::size_t>(n) != sys.row_of.size() || sol.size() != sys.rows())
        throw std::invalid_argument("ppe::scatter_solution: sizes do not match the system");
    const Index* row_of = sys.row_of.data();
    const Real* s = sol.data();
#pragma omp parallel for default(none) firstprivate(n, kind, clip_negative, p, row_of, s) \
    schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (kind[i] == kDummy) continue;  // dummies: from their parent wall particle afterwards
        const Index r = row_of[i];
        const Real pi = r >= 0 ? s[r] : Real(0);  // Dirichlet p = 0 at the free surface
        p[i] = (clip_negative && pi < Real(0)) ? Real(0) : pi;
    }
}

template void assemble<KoshizukaWeight>(Index, const Real*, const Real*, const Real*, const Real*,
                                        const Real*, const std::int32_t*, const std::int32_t*,
                                        const CellListView&, const KoshizukaWeight&,
                                        const KoshizukaWeight&, const Params&, System&);
template void assemble<CubicWeight>(Index, const Real*, const Real*, const Real*, const Real*,
                                    const Real*, const std::int32_t*, const std::int32_t*,
                                    const CellListView&, const CubicWeight&, const CubicWeight&,
                                    const Params&, System&);

}  // namespace wcmps::kernels::ppe
