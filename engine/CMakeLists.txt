# Engine: data structures, case loading, scene, time loop, probes and output.
add_library(wcmps_engine
  particle_store.cpp
  cell_list.cpp
  case_schema.cpp
  case_loader.cpp
  scene.cpp
  dam_break_front.cpp
  simulation.cpp
  probes.cpp
  run.cpp
  run_report.cpp
  restart.cpp
  output_folder.cpp
  probe_recorder.cpp
  resources.cpp
  stop.cpp
  signal.cpp
  shallow_water.cpp
  validation.cpp
  oscillation.cpp
  ppe_solver.cpp
  step_mps.cpp
  step_iisph.cpp
  io/snapshot_writer.cpp
  io/checkpoint.cpp
  io/series_csv.cpp
  io/atomic_file.cpp
)
add_library(wcmps::engine ALIAS wcmps_engine)
target_include_directories(wcmps_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wcmps_engine
  PUBLIC wcmps_kernels wcmps_options tomlplusplus::tomlplusplus Eigen3::Eigen
  PRIVATE wcmps_warnings hdf5::hdf5 nlohmann_json::nlohmann_json)
