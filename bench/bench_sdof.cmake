# Single-DOF stick-slip core compiled into bench_sdof (the plugins it loads are built-ins).
list(APPEND BENCH_EXTRA_SOURCES ${PROJECT_SOURCE_DIR}/plugins/solvers/stick_slip_monte_carlo/sdof_system.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/stick_slip_monte_carlo/block_simulation.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/stick_slip_monte_carlo/reference_cycle.cpp)
