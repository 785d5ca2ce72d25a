# Adaptive stopping in torsional_monte_carlo (tests/control/cli_fem_adaptive.sh).
add_test(NAME cli.control_fem_adaptive COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_fem_adaptive.sh"
                                               "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
