# The fuzz target of the case loader and the --set parser (issue 7), a project of its own:
# it needs clang's libFuzzer, and it compiles only the loader and what it checks a case with
# (the scene's extent and regions), so it needs neither OpenMP nor the rest of the engine. Run it with `tools/dev.sh fuzz [SECONDS]` (see README).
cmake_minimum_required(VERSION 3.25)
project(wcmps_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz target needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(tomlplusplus REQUIRED)
find_package(Boost 1.74 REQUIRED)
get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(loader case/loader case/presets case/resolve case/build case/scene_keys case/solid_keys case/water_keys
           case/probe_keys case/toml_text case/schema io/series_csv io/profile_csv scene/scene
           scene/dam_break_front scene/geometry scene/solids scene/walls scene/water stop
           particle_store)
list(TRANSFORM loader PREPEND ${root}/engine/)
list(TRANSFORM loader APPEND .cpp)
add_executable(case_loader_fuzz case_loader_fuzz.cpp ${loader})
include(${root}/cmake/wcmps_presets.cmake)
wcmps_generate_presets(${root} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(case_loader_fuzz PRIVATE ${root} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(case_loader_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                                                -fno-sanitize-recover=undefined -Wall -Wextra)
target_link_options(case_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_definitions(case_loader_fuzz PRIVATE BOOST_ALLOW_DEPRECATED_HEADERS
                                                   BOOST_GEOMETRY_NO_ROBUSTNESS)
target_link_libraries(case_loader_fuzz PRIVATE tomlplusplus::tomlplusplus Boost::headers)
