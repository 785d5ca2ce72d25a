# Model code of the torsional FEM Monte Carlo compiled into bench_torsional_fem (no export macro in these files).
list(APPEND BENCH_EXTRA_SOURCES ${PROJECT_SOURCE_DIR}/plugins/solvers/torsional_monte_carlo/string_setup.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torsional_monte_carlo/block_run.cpp)
