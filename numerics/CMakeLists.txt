# --- Numerics: the shared numerical library beside the plugin ABI ------------------------------------
# Banded solves, statistics, Gauss-Hermite expectations, linear response, adaptive sampling, the time
# integrators' block interface, the stick-slip component and the range checks plugins share. The plugin ABI
# (host/sdk) does not depend on it; plugins and engines link both. Installed with the SDK, so an out-of-tree
# plugin uses the same checks and integrators as the built-in ones.
file(GLOB DRILLSIM_NUMERICS_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(drillsim_numerics SHARED ${DRILLSIM_NUMERICS_SOURCES})
# banded.cpp's block kernels and stick_slip.cpp's SeverityBlock loops have one copy per instruction-set level
# (drillsim/isa_copies.inc), compiled without contraction so that every level gives the same bits.
drillsim_isa_copies(src/banded.cpp src/stick_slip.cpp)
add_library(drillsim::numerics ALIAS drillsim_numerics)
set_target_properties(drillsim_numerics PROPERTIES OUTPUT_NAME drillsim_numerics VERSION ${PROJECT_VERSION}
                                                   SOVERSION ${PROJECT_VERSION_MAJOR} CXX_VISIBILITY_PRESET default
                                                   VISIBILITY_INLINES_HIDDEN OFF EXPORT_NAME numerics)
target_include_directories(drillsim_numerics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(drillsim_numerics PUBLIC drillsim::sdk PRIVATE drillsim_warnings)
install(TARGETS drillsim_numerics EXPORT drillsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/drillsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
