// SPDX-License-Identifier: MIT
#include "kernels/number_density.hpp"

#include "kernels/detail/neighbor_blocks.hpp"
#include "kernels/weight.hpp"

namespace wcmps::kernels {

namespace {
template <class Weight>
inline Real density_sum(Index i, const Real* WCMPS_RESTRICT x, const Real* WCMPS_RESTRICT y,
                        const CellListView& cells, const Weight& w) {
    const Real xi = x[i], yi = y[i];
    detail::Acc acc;
    // loads: 2 Real per candidate; the self pair and r >= re give w = 0 (no branch).
    detail::for_each_candidate(
        cells, i, [&](Index j, int l) __attribute__((always_inline)) {
            const Real dx = x[j] - xi, dy = y[j] - yi;
            acc.v[l] += w.masked(dx * dx + dy * dy);
        });
    return acc.sum();
}
}  // namespace

template <class Weight>
void number_density(Index n, const Real* x, const Real* y, const CellListView& cells,
                    const Weight& w, Real* n_out) {
#pragma omp parallel for default(none) firstprivate(n, x, y, cells, w, n_out) schedule(static)
    for (Index i = 0; i < n; ++i)
        n_out[i] = density_sum(i, x, y, cells, w);
}

template <class Weight>
void number_density_of_kind(Index n, const Real* x, const Real* y, const std::int32_t* kind,
                            std::int32_t target_kind, const CellListView& cells, const Weight& w,
                            Real* n_out) {
#pragma omp parallel for default(none) firstprivate(n, x, y, kind, target_kind, cells, w, n_out) \
    schedule(static)
    for (Index i = 0; i < n; ++i)
        n_out[i] = kind[i] == target_kind ? density_sum(i, x, y, cells, w) : Real(0);
}

template void number_density<CubicWeight>(Index, const Real*, const Real*, const CellListView&,
                                          const CubicWeight&, Real*);
template void number_density<KoshizukaWeight>(Index, const Real*, const Real*, const CellListView&,
                                              const KoshizukaWeight&, Real*);
template void number_density_of_kind<CubicWeight>(Index, const Real*, const Real*,
                                                  const std::int32_t*, std::int32_t,
                                                  const CellListView&, const CubicWeight&, Real*);
template void number_density_of_kind<KoshizukaWeight>(Index, const Real*, const Real*,
                                                      const std::int32_t*, std::int32_t,
                                                      const CellListView&, const KoshizukaWeight&,
                                                      Real*);

}  // namespace wcmps::kernels
