# GoogleTest suite; tests mirror the source tree (tests/engine/x_test.cpp tests engine/x.cpp,
# tests/engine/analysis/x_test.cpp engine/analysis/x.cpp). Every test links the driver, which
# brings the analysis, the engine and the kernels.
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
  target_link_libraries(${target} PRIVATE wcmps::driver wcmps_test_support GTest::gtest_main
                                          wcmps_warnings hdf5::hdf5 nlohmann_json::nlohmann_json)
  # One OpenMP thread per test and ctest -j2: two tests fill the two cores. Two 2-thread tests
  # at once put four spinning OpenMP threads on two cores, and libgomp's busy-wait barriers then
  # make each run about 10x slower (measured: the coarse dam break 4.7 s alone, 50 s as one of
  # two). Results do not depend on the thread count (the *Thread* tests check it); those tests
  # set 1 and 2 threads themselves and take both cores (PROCESSORS 2) so nothing runs beside them.
  gtest_discover_tests(${target} TEST_FILTER "-*Thread*"
                       PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${target} TEST_FILTER "*Thread*"
                       PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=2 PROCESSORS 2
                       DISCOVERY_TIMEOUT 60)
endfunction()

wcmps_add_test(engine/morton unit)
wcmps_add_test(engine/particle_store unit)
wcmps_add_test(engine/cell_list unit)
wcmps_add_test(engine/case/loader unit)
wcmps_add_test(engine/case/solid_keys unit)
wcmps_add_test(engine/case/water_keys unit)
wcmps_add_test(engine/scene/scene unit)
wcmps_add_test(engine/scene/walls unit)
wcmps_add_test(engine/scene/geometry unit)
wcmps_add_test(engine/scene/water physics)
wcmps_add_test(engine/analysis/probes unit)
wcmps_add_test(engine/analysis/loads physics)
wcmps_add_test(engine/analysis/body_sensor physics)
wcmps_add_test(engine/io/snapshot_writer unit)
wcmps_add_test(engine/io/checkpoint physics)
wcmps_add_test(engine/driver/output_folder unit)
wcmps_add_test(engine/driver/resources unit)
wcmps_add_test(engine/driver/run physics)
wcmps_add_test(engine/golden_runs physics)
wcmps_add_test(engine/analysis/signal unit)
wcmps_add_test(engine/analysis/shallow_water unit)
wcmps_add_test(engine/analysis/oscillation unit)
wcmps_add_test(kernels/linear/ppe_cg unit)
wcmps_add_test(kernels/lattice unit)
wcmps_add_test(kernels/number_density unit)
wcmps_add_test(kernels/viscous unit)
wcmps_add_test(kernels/pressure unit)
wcmps_add_test(kernels/collision unit)
wcmps_add_test(kernels/ppe unit)
wcmps_add_test(kernels/threading unit)
wcmps_add_test(kernels/iisph unit)
wcmps_add_test(kernels/integrate unit)
wcmps_add_test(kernels/detail/neighbor_blocks unit)
wcmps_add_test(engine/simulation physics)
wcmps_add_test(engine/methods physics)
wcmps_add_test(engine/stability physics)
wcmps_add_test(engine/analysis/oscillation_regression physics)
wcmps_add_test(engine/analysis/probes_physics physics)

# The apps, run as a user runs them (exit status, messages, outputs).
wcmps_add_test(apps/dambreak_dry app)
add_dependencies(test_apps_dambreak_dry dambreak_dry dambreak_wet)
target_compile_definitions(test_apps_dambreak_dry PRIVATE
  WCMPS_DAMBREAK_DRY="$<TARGET_FILE:dambreak_dry>" WCMPS_DAMBREAK_WET="$<TARGET_FILE:dambreak_wet>")

# The validation cases at coarse resolution (seconds each) with error bounds.
wcmps_add_test(cases/cases physics)

# The full validation (all resolutions, the report and its plots): 32 minutes on 2 cores (2026-12-13).
add_test(NAME validation.full_suite
         COMMAND ${PROJECT_SOURCE_DIR}/tools/run_validation.sh ${PROJECT_BINARY_DIR}/validation)
set_tests_properties(validation.full_suite PROPERTIES LABELS validation TIMEOUT 5400
                     ENVIRONMENT "WCMPS_BIN=${PROJECT_BINARY_DIR}/apps;OMP_NUM_THREADS=2")

# The layers (ARCHITECTURE.md): no #include may point the wrong way; and the check itself must
# fail on each tree that breaks a rule: a kernel that includes the engine (tests/tools/layers_bad,
# with a core header that includes a kernel), an engine file that includes the analysis
# (layers_bad_engine) and an analysis file that includes the driver (layers_bad_analysis).
add_test(NAME Layers.IncludesPointOneWay
         COMMAND ${WCMPS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Layers.IncludesPointOneWay PROPERTIES LABELS unit)
foreach(bad IN ITEMS "AKernelThatIncludesTheEngine;layers_bad"
                     "AnEngineFileThatIncludesTheAnalysis;layers_bad_engine"
                     "AnAnalysisFileThatIncludesTheDriver;layers_bad_analysis")
  list(GET bad 0 what)
  list(GET bad 1 tree)
  add_test(NAME Layers.TheCheckRefuses${what}
           COMMAND ${WCMPS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                   ${PROJECT_SOURCE_DIR}/tests/tools/${tree})
  set_tests_properties(Layers.TheCheckRefuses${what} PROPERTIES LABELS unit WILL_FAIL TRUE)
endforeach()

# The lengths: no source file over 500 lines, no function over 80 (tables allowed by name in the
# script); and the check must refuse a tree with one 90-line function (tests/tools/lengths_bad).
add_test(NAME Lengths.FilesAndFunctionsStayShort
         COMMAND ${WCMPS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_lengths.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Lengths.FilesAndFunctionsStayShort PROPERTIES LABELS unit)
add_test(NAME Lengths.TheCheckRefusesA90LineFunction
         COMMAND ${WCMPS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_lengths.py
                 ${PROJECT_SOURCE_DIR}/tests/tools/lengths_bad)
set_tests_properties(Lengths.TheCheckRefusesA90LineFunction PROPERTIES LABELS unit WILL_FAIL TRUE)

# Every method.md citation names a section of docs/method.md; every relative Markdown link
# points at something that exists.
add_test(NAME Docs.CitationsAndLinksResolve
         COMMAND ${WCMPS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_docs.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.CitationsAndLinksResolve PROPERTIES LABELS unit)
add_test(NAME Docs.TheCheckRefusesAMissingSectionAndABrokenLink
         COMMAND ${WCMPS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_docs.py
                 ${PROJECT_SOURCE_DIR}/tests/tools/docs_bad)
set_tests_properties(Docs.TheCheckRefusesAMissingSectionAndABrokenLink
                     PROPERTIES LABELS unit WILL_FAIL TRUE)
