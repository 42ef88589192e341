# Driver: a run from a case to its output folder (the loop around the simulation, probes.csv,
# the report in summary.json, restarts, the output folder's rule, the resources). It sees
# analysis, the engine, kernels/ and core/ (ARCHITECTURE.md).
add_library(wcmps_driver
  run.cpp
  run_report.cpp
  loads_report.cpp
  preview.cpp
  run_messages.cpp
  restart.cpp
  output_folder.cpp
  probe_recorder.cpp
  resources.cpp
)
add_library(wcmps::driver ALIAS wcmps_driver)
# nlohmann_json: restart.hpp and run_report.hpp expose it (PUBLIC).
target_link_libraries(wcmps_driver PUBLIC wcmps_analysis nlohmann_json::nlohmann_json
                                   PRIVATE wcmps_warnings)
