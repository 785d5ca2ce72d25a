# --- SDK: the headers and the small shared library every plugin links -------------------------------
file(GLOB DRILLSIM_SDK_SOURCES CONFIGURE_DEPENDS sdk/src/*.cpp)
add_library(drillsim_sdk SHARED ${DRILLSIM_SDK_SOURCES})
add_library(drillsim::sdk ALIAS drillsim_sdk)
set_target_properties(drillsim_sdk PROPERTIES OUTPUT_NAME drillsim_sdk VERSION ${PROJECT_VERSION}
                                              SOVERSION ${PROJECT_VERSION_MAJOR} CXX_VISIBILITY_PRESET default
                                              VISIBILITY_INLINES_HIDDEN OFF EXPORT_NAME sdk)
target_include_directories(drillsim_sdk PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(drillsim_sdk SYSTEM PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)
target_link_libraries(drillsim_sdk PUBLIC Eigen3::Eigen Boost::headers PRIVATE drillsim_warnings)
target_compile_features(drillsim_sdk PUBLIC cxx_std_20)
# One copy of the normals per instruction-set level (drillsim/isa_copies.inc), without contraction.
# -fschedule-insns (with register pressure in mind) interleaves the kernel's two independent vectors of pairs
# per iteration, which GCC's x86 default does not: 2.4 -> 1.6 ns per normal on AVX-512 (docs/performance.md).
set_source_files_properties(sdk/src/random_block.cpp PROPERTIES COMPILE_OPTIONS "-fschedule-insns;-fsched-pressure")
drillsim_isa_copies(sdk/src/random_block.cpp)
install(TARGETS drillsim_sdk EXPORT drillsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY sdk/include/drillsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# --- Host core: loader, config, runner (a static library so the tests can drive it directly) ----------
configure_file(src/build_info.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/drillsim/build_info.hpp" @ONLY)
file(GLOB DRILLSIM_HOST_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM DRILLSIM_HOST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp")
add_library(drillsim_host STATIC ${DRILLSIM_HOST_SOURCES})
# Position-independent, as the Python module (a shared object, python/) links it; said here as well as by the
# top-level CMAKE_POSITION_INDEPENDENT_CODE so the module does not depend on that default.
set_target_properties(drillsim_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(drillsim_host PUBLIC src "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(drillsim_host PUBLIC drillsim::sdk Boost::filesystem tomlplusplus::tomlplusplus CLI11::CLI11
                                           Threads::Threads ${CMAKE_DL_LIBS} PRIVATE drillsim_warnings)
# results.h5 gets the run's metadata from the host once run.json is known (results_metadata.cpp).
find_package(HDF5 REQUIRED COMPONENTS CXX)
target_link_libraries(drillsim_host PRIVATE ${HDF5_CXX_LIBRARIES})
target_include_directories(drillsim_host SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(drillsim_host PUBLIC DRILLSIM_PLUGIN_RELATIVE_DIR="../${DRILLSIM_PLUGIN_DIR}")
if(MPI_FOUND)
  target_link_libraries(drillsim_host PUBLIC MPI::MPI_CXX)
  target_compile_definitions(drillsim_host PUBLIC DRILLSIM_HAVE_MPI=1)
endif()

add_executable(drillsim src/main.cpp)
target_link_libraries(drillsim PRIVATE drillsim_host drillsim_warnings)
set_target_properties(drillsim PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS drillsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
