# GoogleTest suite; tests mirror the source tree (tests/engine/x_test.cpp tests engine/x.cpp).
# Labels: unit (fast, also under the sanitizers), physics (short simulations), app (runs the
# executables), validation (long; not in the default suite).
include(GoogleTest)

add_library(wcmps_test_support INTERFACE)
target_include_directories(wcmps_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(wcmps_test_support INTERFACE
  WCMPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WCMPS_BINARY_DIR="${PROJECT_BINARY_DIR}")

function(wcmps_add_test unit label)
  string(REPLACE "/" "_" target "test_${unit}")
  add_executable(${target} ${unit}_test.cpp)
  target_link_libraries(${target} PRIVATE wcmps::engine wcmps_test_support GTest::gtest_main
                                          wcmps_warnings hdf5::hdf5 nlohmann_json::nlohmann_json)
  gtest_discover_tests(${target} PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=2
                       DISCOVERY_TIMEOUT 60)
endfunction()

wcmps_add_test(engine/morton unit)
wcmps_add_test(engine/particle_store unit)
wcmps_add_test(engine/cell_list unit)
wcmps_add_test(engine/case_loader unit)
wcmps_add_test(engine/scene unit)
wcmps_add_test(engine/probes unit)
wcmps_add_test(engine/io/snapshot_writer unit)
wcmps_add_test(engine/signal unit)
wcmps_add_test(engine/shallow_water unit)
wcmps_add_test(kernels/lattice unit)
wcmps_add_test(kernels/number_density unit)
wcmps_add_test(kernels/viscous unit)
wcmps_add_test(kernels/pressure unit)
wcmps_add_test(kernels/collision unit)
wcmps_add_test(kernels/threading unit)
wcmps_add_test(engine/simulation physics)

# The apps, run as a user runs them (exit status, messages, outputs).
wcmps_add_test(apps/dambreak_dry app)
add_dependencies(test_apps_dambreak_dry dambreak_dry)
target_compile_definitions(test_apps_dambreak_dry PRIVATE
  WCMPS_DAMBREAK_DRY="$<TARGET_FILE:dambreak_dry>")
