# Kernels: pure neighbour loops over SoA arrays and cell ranges; they see only header-only
# views of the engine (types.hpp, cell_list.hpp's CellListView).
add_library(wcmps_kernels
  number_density.cpp
  pressure.cpp
  pressure_single.cpp
  viscous.cpp
  collision.cpp
  ppe.cpp
  iisph.cpp
  integrate.cpp
  linear/ppe_cg.cpp
  linear/iisph_jacobi.cpp
  detail/neighbor_blocks.cpp
)
target_include_directories(wcmps_kernels PUBLIC ${PROJECT_SOURCE_DIR})
# Eigen: the sparse matrix of the pressure Poisson equation (ppe.hpp exposes it: PUBLIC).
target_link_libraries(wcmps_kernels PUBLIC wcmps_options Eigen3::Eigen PRIVATE wcmps_warnings)
# The neighbour loops select instead of branching; without FP-trap semantics the vectoriser
# may evaluate both sides (results are unchanged: no code here relies on FP exceptions).
target_compile_options(wcmps_kernels PRIVATE -fno-trapping-math)
