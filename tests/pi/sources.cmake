# The path-integration engine (pure numerics, no plugin boundary) compiled into the test binary.
list(APPEND DRILLSIM_TEST_EXTRA_SOURCES
     ${PROJECT_SOURCE_DIR}/plugins/solvers/path_integration/engine/grid.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/path_integration/engine/transition.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/path_integration/engine/path_integrator.cpp)
