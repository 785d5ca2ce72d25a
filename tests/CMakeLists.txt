find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 binary; each area keeps its tests in its own folder (tests/<area>/test_*.cpp).
# Model code a test calls directly from inside a plugin (pure code without the export macro) is linked from
# the plugin's object library (drillsim_add_model_code): the area's tests/<area>/sources.cmake appends the
# library names to DRILLSIM_TEST_EXTRA_LIBRARIES, so nothing is compiled twice.
# DRILLSIM_TEST_AREAS (e.g. "host;drag") restricts the build to some areas while iterating on them.
set(DRILLSIM_TEST_AREAS "" CACHE STRING "Test areas (folders of tests/) to build; empty: all")
if(DRILLSIM_TEST_AREAS)
  set(area_globs "")
  foreach(area IN LISTS DRILLSIM_TEST_AREAS)
    list(APPEND area_globs "${CMAKE_CURRENT_SOURCE_DIR}/${area}")
  endforeach()
else()
  set(area_globs "${CMAKE_CURRENT_SOURCE_DIR}/*")
endif()
set(test_sources "")
set(area_sources "")
set(cli_tests "")
foreach(glob IN LISTS area_globs)
  file(GLOB_RECURSE found CONFIGURE_DEPENDS "${glob}/test_*.cpp")
  list(APPEND test_sources ${found})
  file(GLOB found CONFIGURE_DEPENDS "${glob}/sources.cmake")
  list(APPEND area_sources ${found})
  file(GLOB found CONFIGURE_DEPENDS "${glob}/cli_*.cmake")
  list(APPEND cli_tests ${found})
endforeach()
set(DRILLSIM_TEST_EXTRA_LIBRARIES "")
foreach(f IN LISTS area_sources)
  include("${f}")
endforeach()

add_executable(drillsim_tests main.cpp ${test_sources})
target_include_directories(drillsim_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
# Catch2, Eigen and the SDK are parsed once for the ~40 test files (CI builds the suite twice). main.cpp defines
# CATCH_CONFIG_MAIN before its include, so it keeps its own.
target_precompile_headers(drillsim_tests PRIVATE <catch2/catch.hpp> <drillsim/sdk.hpp> <Eigen/Dense> <cmath>
                          <string> <vector> <map> <sstream> <fstream> <algorithm>)
set_source_files_properties(main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
if(DRILLSIM_SANITIZE)
  # main.cpp is Catch2's own runner (its whole implementation), not code under test: instrumenting it cost ~75 s of
  # the sanitizer build's compile time. The test files, the SDK and the plugins stay instrumented.
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O0;-fno-sanitize=all")
endif()
# Each area's test files are compiled as one unit (a unity build grouped by folder): the area parses Catch2,
# Eigen and its support headers once, which halves the suite's compile time (CI builds it twice). Files of one
# area therefore keep distinct names at file scope. -DDRILLSIM_TEST_UNITY=OFF compiles file by file.
option(DRILLSIM_TEST_UNITY "Compile each tests/<area> as one unit" ON)
if(DRILLSIM_TEST_UNITY)
  set_target_properties(drillsim_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  foreach(source IN LISTS test_sources)
    get_filename_component(area "${source}" DIRECTORY)
    get_filename_component(area "${area}" NAME)
    set_source_files_properties("${source}" PROPERTIES UNITY_GROUP "${area}")
  endforeach()
endif()
target_link_libraries(drillsim_tests PRIVATE drillsim_host drillsim::numerics Catch2::Catch2 drillsim_warnings ${DRILLSIM_TEST_EXTRA_LIBRARIES})
# ctest runs every Catch2 test case as its own process, so the binary's start-up is paid ~400 times per stage. As a
# position-independent executable the sanitized binary (180 MB: the engines' objects and the sanitizers'
# metadata) has 1.7 million relative relocations to apply at each start, 0.13 s of CPU; linked at a fixed address
# it has 5 thousand. Measured on the sanitized build: 0.33 -> 0.20 s CPU per start (docs/performance.md, "Build
# and CI time"). Nothing is lost: a test binary is never loaded as a library, and ASLR of a test runner buys nothing.
target_link_options(drillsim_tests PRIVATE -no-pie)
target_compile_definitions(drillsim_tests PRIVATE DRILLSIM_TEST_PLUGIN_DIR="${DRILLSIM_PLUGIN_OUTPUT_DIR}"
                                                  DRILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  DRILLSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
get_property(builtin_plugins GLOBAL PROPERTY DRILLSIM_BUILTIN_PLUGINS)
if(builtin_plugins)
  add_dependencies(drillsim_tests drillsim ${builtin_plugins})
endif()
catch_discover_tests(drillsim_tests WORKING_DIRECTORY "${PROJECT_BINARY_DIR}")

# Tests that drive the built executable end to end (tests/<area>/cli_*.cmake register them).
foreach(f IN LISTS cli_tests)
  include("${f}")
endforeach()
