# Engine: the simulation (data structures, case loading, scene, the time step, snapshots and
# checkpoints in io/). It sees kernels/ and core/, never analysis/ or driver/ (ARCHITECTURE.md).
add_library(wcmps_engine
  particle_store.cpp
  cell_list.cpp
  case/schema.cpp
  case/loader.cpp
  case/presets.cpp
  case/resolve.cpp
  case/build.cpp
  case/scene_keys.cpp
  case/solid_keys.cpp
  case/water_keys.cpp
  case/probe_keys.cpp
  case/toml_text.cpp
  scene/scene.cpp
  scene/geometry.cpp
  scene/solids.cpp
  scene/walls.cpp
  scene/water.cpp
  scene/dam_break_front.cpp
  simulation.cpp
  stop.cpp
  step_state.cpp
  solvers/solver.cpp
  solvers/stages.cpp
  solvers/wcmps.cpp
  solvers/implicit_mps.cpp
  solvers/iisph.cpp
  io/snapshot_writer.cpp
  io/checkpoint.cpp
  io/series_csv.cpp
  io/profile_csv.cpp
  io/atomic_file.cpp
)
add_library(wcmps::engine ALIAS wcmps_engine)
target_include_directories(wcmps_engine PUBLIC ${PROJECT_SOURCE_DIR})
# Boost.Geometry (header-only, Debian's libboost-dev) for the scene's polygons; its 1.74
# headers include a deprecated Boost header and say so at every inclusion. Without
# BOOST_GEOMETRY_NO_ROBUSTNESS its boolean operations rescale the coordinates to an integer grid
# and move the points where outlines cross by up to 1e-8 of the scene's extent (a bed closed to
# the floor met it at y = -3.6e-8 m); without the rescaling they are exact to round-off.
target_compile_definitions(wcmps_engine PUBLIC BOOST_ALLOW_DEPRECATED_HEADERS BOOST_GEOMETRY_NO_ROBUSTNESS)
target_link_libraries(wcmps_engine
  PUBLIC wcmps_kernels wcmps_options tomlplusplus::tomlplusplus Eigen3::Eigen Boost::headers
  PRIVATE wcmps_warnings hdf5::hdf5 nlohmann_json::nlohmann_json)

# The remedies presets (cases/presets/*.toml) embedded for the loader: case_presets_data.hpp.
include(${PROJECT_SOURCE_DIR}/cmake/wcmps_presets.cmake)
wcmps_generate_presets(${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(wcmps_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_subdirectory(analysis)
add_subdirectory(driver)
