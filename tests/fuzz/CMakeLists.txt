# The fuzz target of the case loader and the --set parser (issue 7), a project of its own:
# it needs clang's libFuzzer, and it compiles only the loader, so it needs neither OpenMP nor
# the rest of the engine. Run it with `tools/dev.sh fuzz [SECONDS]` (see README).
cmake_minimum_required(VERSION 3.25)
project(wcmps_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz target needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(tomlplusplus REQUIRED)
get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
add_executable(case_loader_fuzz case_loader_fuzz.cpp ${root}/engine/case_loader.cpp
                                ${root}/engine/case_schema.cpp ${root}/engine/io/series_csv.cpp)
target_include_directories(case_loader_fuzz PRIVATE ${root})
target_compile_options(case_loader_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                                                -fno-sanitize-recover=undefined -Wall -Wextra)
target_link_options(case_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(case_loader_fuzz PRIVATE tomlplusplus::tomlplusplus)
