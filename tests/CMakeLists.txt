find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 binary; each area keeps its tests in its own folder (tests/<area>/test_*.cpp).
# Sources a test needs from inside a plugin (pure model code without the export macro) are added by the
# area's tests/<area>/sources.cmake, which appends to DRILLSIM_TEST_EXTRA_SOURCES.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
set(DRILLSIM_TEST_EXTRA_SOURCES "")
file(GLOB area_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/sources.cmake")
foreach(f IN LISTS area_sources)
  include("${f}")
endforeach()

add_executable(drillsim_tests main.cpp ${test_sources} ${DRILLSIM_TEST_EXTRA_SOURCES})
target_include_directories(drillsim_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
target_link_libraries(drillsim_tests PRIVATE drillsim_host Catch2::Catch2 drillsim_warnings)
target_compile_definitions(drillsim_tests PRIVATE DRILLSIM_TEST_PLUGIN_DIR="${DRILLSIM_PLUGIN_OUTPUT_DIR}"
                                                  DRILLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  DRILLSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
get_property(builtin_plugins GLOBAL PROPERTY DRILLSIM_BUILTIN_PLUGINS)
if(builtin_plugins)
  add_dependencies(drillsim_tests drillsim ${builtin_plugins})
endif()
catch_discover_tests(drillsim_tests WORKING_DIRECTORY "${PROJECT_BINARY_DIR}")

# Tests that drive the built executable end to end (tests/<area>/cli_*.cmake register them).
file(GLOB cli_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/cli_*.cmake")
foreach(f IN LISTS cli_tests)
  include("${f}")
endforeach()
