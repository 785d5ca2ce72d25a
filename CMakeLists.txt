cmake_minimum_required(VERSION 3.25)
project(drillsim VERSION 0.1.0 DESCRIPTION "Drillstring mechanics from a random viewpoint" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRILLSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRILLSIM_TESTS "Build the test suite" ON)
option(DRILLSIM_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
set(DRILLSIM_MPI "AUTO" CACHE STRING "Use MPI: AUTO (if found), ON (required), OFF")

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# Every artefact lands in the install layout already, so build/bin/drillsim finds its plugins at
# ../lib/drillsim/plugins exactly as an installed copy does.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")
set(DRILLSIM_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/drillsim/plugins")
set(DRILLSIM_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${DRILLSIM_PLUGIN_DIR}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# The Python package (python/, docs/python.md): on by default when pybind11, Python 3's development files and numpy
# are found. The interpreter is the first `python3` on PATH that imports numpy (a user's own python3, e.g. one from
# pyenv, may shadow the system's without it); -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(DRILLSIM_PYTHON3_ON_PATH python3)
  foreach(candidate IN ITEMS "${DRILLSIM_PYTHON3_ON_PATH}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE has_numpy OUTPUT_QUIET ERROR_QUIET)
      if(has_numpy EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python 3 interpreter (with numpy) for the module")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG QUIET)
set(drillsim_python_default OFF)
if(Python3_Development.Module_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(drillsim_python_default ON)
endif()
option(DRILLSIM_PYTHON "Build the Python package drillsim (needs pybind11, Python 3 headers, numpy)"
       ${drillsim_python_default})
if(DRILLSIM_PYTHON AND NOT drillsim_python_default)
  message(FATAL_ERROR "DRILLSIM_PYTHON=ON needs pybind11 (pybind11-dev), Python 3's headers (python3-dev) and numpy "
                      "(python3-numpy); found pybind11: ${pybind11_FOUND}, headers: ${Python3_Development.Module_FOUND}, "
                      "numpy: ${Python3_NumPy_FOUND}")
endif()

if(NOT DRILLSIM_MPI STREQUAL "OFF")
  if(DRILLSIM_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
endif()

add_library(drillsim_warnings INTERFACE)
target_compile_options(drillsim_warnings INTERFACE -Wall -Wextra -Werror)
# GCC 12 reports -Wrestrict inside std::string's operator+ at -O2 (GCC bug 105329, a false positive in
# libstdc++ itself); it is the only warning exempted.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(drillsim_warnings INTERFACE -Wno-restrict)
endif()

if(DRILLSIM_SANITIZE)
  # With sanitizers at -O1, GCC 12 reports -Wmaybe-uninitialized inside std::regex / std::function as used
  # by Catch2 (false positives in library code); the Release build keeps the warning as an error.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE DRILLSIM_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DRILLSIM_GIT_REVISION)
  set(DRILLSIM_GIT_REVISION "unknown")
endif()

include(DrillsimPlugin)

add_subdirectory(host)
add_subdirectory(numerics)

# A precompiled header for the engines and plugins: nearly all of their ~85 files parse the SDK (Boost.DLL, Eigen;
# 3.4 s of CPU for the header alone), and a fresh clone (CI) compiles them twice, Release and sanitized. They share
# one header, precompiled once by drillsim_model_pch (their compile flags are the same; see drillsim_add_plugin);
# measured per file it saves 6-52 % of the compile CPU time (docs/performance.md, "Build and CI time"). Off by
# default: the forced-in headers change g++ 12's -O3 inlining, and std::string then trips a -Wstringop-overflow
# false positive (an error under -Werror) in files that compile cleanly without them: the host's config_error.cpp
# (so the host has none) and plugins/post/csv/csv.cpp; every other engine and plugin file passed. Builds with ccache
# (where it is off anyway: ccache does not cache a file that uses a precompiled header unless its sloppiness is set)
# would not see such a failure before CI does.
option(DRILLSIM_PCH "Precompile the SDK and Eigen headers for the engines and plugins" OFF)
if(DRILLSIM_PCH)
  file(CONFIGURE OUTPUT "${PROJECT_BINARY_DIR}/generated/drillsim_model_pch.cpp"
       CONTENT "// Empty: drillsim_model_pch exists to build the precompiled header the engines and plugins reuse.\n")
  add_library(drillsim_model_pch OBJECT "${PROJECT_BINARY_DIR}/generated/drillsim_model_pch.cpp")
  target_link_libraries(drillsim_model_pch PRIVATE drillsim::sdk drillsim::numerics drillsim_warnings)
  target_precompile_headers(drillsim_model_pch PRIVATE <drillsim/sdk.hpp> <Eigen/Dense> <cmath> <string> <vector>
                            <algorithm> <stdexcept>)
endif()

add_subdirectory(engines)
add_subdirectory(plugins)
if(DRILLSIM_PYTHON)
  add_subdirectory(python)
endif()

if(DRILLSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DRILLSIM_BENCH AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

# Installed CMake package: find_package(drillsim) gives drillsim::sdk, drillsim::numerics and drillsim_add_plugin().
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/drillsimConfig.cmake.in "${PROJECT_BINARY_DIR}/drillsimConfig.cmake"
                              INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/drillsim")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/drillsimConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/drillsimConfig.cmake" "${PROJECT_BINARY_DIR}/drillsimConfigVersion.cmake"
              cmake/DrillsimPlugin.cmake DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/drillsim")
install(EXPORT drillsimTargets NAMESPACE drillsim:: DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/drillsim")
install(DIRECTORY configs/ DESTINATION "${CMAKE_INSTALL_DATADIR}/drillsim/configs")
