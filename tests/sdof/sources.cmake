# Pure single-DOF stick-slip code compiled into the test binary (no export macro in these files).
list(APPEND DRILLSIM_TEST_EXTRA_SOURCES
     ${PROJECT_SOURCE_DIR}/plugins/elements/sdof_torsional/drillstring_geometry.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/stick_slip_monte_carlo/sdof_system.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/stick_slip_monte_carlo/block_simulation.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/stick_slip_monte_carlo/reference_cycle.cpp)
