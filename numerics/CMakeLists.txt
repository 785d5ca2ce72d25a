# --- Numerics: the shared numerical library beside the plugin ABI ------------------------------------
# Banded solves, statistics, Gauss-Hermite expectations, linear response, adaptive sampling, the time
# integrators' block interface, the stick-slip component and the range checks plugins share. The plugin ABI
# (host/sdk) does not depend on it; plugins and engines link both. Installed with the SDK, so an out-of-tree
# plugin uses the same checks and integrators as the built-in ones.
file(GLOB DRILLSIM_NUMERICS_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(drillsim_numerics SHARED ${DRILLSIM_NUMERICS_SOURCES})
# banded.cpp's block kernels have an AVX-512F clone, and AVX-512F brings FMA: without contraction every clone gives
# the same bits (drillsim/banded.hpp).
set_source_files_properties(src/banded.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# So do stick_slip.cpp's SeverityBlock loops (severity_kernels.inc); its other code is baseline, without FMA.
set_source_files_properties(src/stick_slip.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_library(drillsim::numerics ALIAS drillsim_numerics)
set_target_properties(drillsim_numerics PROPERTIES OUTPUT_NAME drillsim_numerics VERSION ${PROJECT_VERSION}
                                                   SOVERSION ${PROJECT_VERSION_MAJOR} CXX_VISIBILITY_PRESET default
                                                   VISIBILITY_INLINES_HIDDEN OFF EXPORT_NAME numerics)
target_include_directories(drillsim_numerics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(drillsim_numerics PUBLIC drillsim::sdk PRIVATE drillsim_warnings)
install(TARGETS drillsim_numerics EXPORT drillsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/drillsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
