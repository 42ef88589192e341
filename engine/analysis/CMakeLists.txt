# Analysis: what a run is measured by and compared with (probes, signal processing, the
# oscillation statistics, the shallow-water solutions, the errors against references). It sees
# the engine, kernels/ and core/, never driver/ (ARCHITECTURE.md).
add_library(wcmps_analysis
  probes.cpp
  loads.cpp
  body_sensor.cpp
  signal.cpp
  oscillation.cpp
  shallow_water.cpp
  validation.cpp
)
add_library(wcmps::analysis ALIAS wcmps_analysis)
target_link_libraries(wcmps_analysis PUBLIC wcmps_engine PRIVATE wcmps_warnings)
