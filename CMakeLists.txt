# wcmps: weakly-compressible MPS engine for 2-D free-surface flow (dam breaks, wave impact).
cmake_minimum_required(VERSION 3.25)
project(wcmps VERSION 0.1.0 LANGUAGES C CXX)

include(FeatureSummary)

option(WCMPS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WCMPS_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(WCMPS_NATIVE_ARCH "Compile for the build machine's CPU (-march=native)" OFF)
option(WCMPS_WERROR "Treat warnings as errors" OFF)
option(WCMPS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies: all from Debian packages, no downloads at build time.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Geometry for the scene's polygons
find_package(Python3 COMPONENTS Interpreter)
set_package_properties(OpenMP PROPERTIES TYPE REQUIRED PURPOSE "shared-memory parallel kernels")
set_package_properties(HDF5 PROPERTIES TYPE REQUIRED PURPOSE "particle snapshots")
set_package_properties(tomlplusplus PROPERTIES TYPE REQUIRED PURPOSE "case files")
set_package_properties(CLI11 PROPERTIES TYPE REQUIRED PURPOSE "command lines of the apps")
set_package_properties(Boost PROPERTIES TYPE REQUIRED PURPOSE "the scene's polygons (Boost.Geometry)")

# Option targets instead of global flags.
add_library(wcmps_warnings INTERFACE)
target_compile_options(wcmps_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(wcmps_warnings INTERFACE -Wno-restrict)
endif()
if(WCMPS_WERROR)
  target_compile_options(wcmps_warnings INTERFACE -Werror)
endif()

add_library(wcmps_options INTERFACE)
# -fno-math-errno lets sqrt vectorise; no -ffast-math: NaN detection must keep working.
target_compile_options(wcmps_options INTERFACE -fno-math-errno $<$<CONFIG:Release>:-O3>)
if(WCMPS_NATIVE_ARCH)
  target_compile_options(wcmps_options INTERFACE -march=native -mprefer-vector-width=512)
endif()
if(WCMPS_SANITIZE)
  target_compile_options(wcmps_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(wcmps_options INTERFACE -fsanitize=address,undefined)
endif()
target_link_libraries(wcmps_options INTERFACE OpenMP::OpenMP_CXX)

# Where the apps find the plotting tools and the shipped cases (compile-time, build tree only).
set(WCMPS_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter with matplotlib/numpy/h5py")

add_subdirectory(engine)
add_subdirectory(kernels)
add_subdirectory(apps)

if(WCMPS_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WCMPS_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()

feature_summary(WHAT ALL)
