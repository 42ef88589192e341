# Thin apps: command line -> case -> engine run -> plots. No physics here.

# Embed a case file into a generated header, so that the app runs with no arguments from any
# folder. The header lives in the build tree; so do the paths it names.
function(wcmps_embed_case target case_name)
  set(case_file ${PROJECT_SOURCE_DIR}/cases/${case_name}/case.toml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${case_file})
  file(READ ${case_file} WCMPS_CASE_TEXT)
  set(WCMPS_CASE_NAME ${case_name})
  set(WCMPS_CASE_DIR ${PROJECT_SOURCE_DIR}/cases/${case_name})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/${target}/embedded_case.hpp)
  configure_file(${PROJECT_SOURCE_DIR}/apps/common/embedded_case.hpp.in ${out} @ONLY)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/${target})
endfunction()

add_library(wcmps_app_common STATIC common/app_main.cpp)
target_link_libraries(wcmps_app_common PUBLIC wcmps::driver CLI11::CLI11 PRIVATE wcmps_warnings)
target_compile_definitions(wcmps_app_common PRIVATE
  WCMPS_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools" WCMPS_PYTHON="${WCMPS_PYTHON}")

add_executable(dambreak_dry dambreak_dry.cpp)
target_link_libraries(dambreak_dry PRIVATE wcmps_app_common wcmps_warnings)
wcmps_embed_case(dambreak_dry zhou_1999)

add_executable(dambreak_wet dambreak_wet.cpp)
target_link_libraries(dambreak_wet PRIVATE wcmps_app_common wcmps_warnings)
wcmps_embed_case(dambreak_wet janosi_2004)
