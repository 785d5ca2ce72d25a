# The general Monte Carlo's stick-slip events against the chapter-4 single-DOF engine, and the controllers end to end.
add_test(NAME cli.control_stick_slip COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_control.sh"
                                             "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
# Random friction coefficients, adaptive stopping and the linear check of monte_carlo against closed forms and the
# Monte Carlo onset of stick-slip.
add_test(NAME long:cli.control_regime COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_regime.sh"
                                           "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
