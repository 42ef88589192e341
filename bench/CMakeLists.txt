# Google Benchmark suite; mirrors the hot parts of engine/ and kernels/.
# Run: build/release/bench/wcmps_bench --benchmark_out=bench.json --benchmark_out_format=json
add_executable(wcmps_bench
  kernels/kernels_bench.cpp
  kernels/implicit_bench.cpp
  engine/cell_list_bench.cpp
  engine/step_bench.cpp
  engine/scene_bench.cpp
)
target_link_libraries(wcmps_bench PRIVATE wcmps::engine benchmark::benchmark benchmark::benchmark_main
                                          wcmps_warnings)
target_include_directories(wcmps_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(wcmps_bench PRIVATE WCMPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
