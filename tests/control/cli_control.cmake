# The general Monte Carlo's stick-slip events against the chapter-4 single-DOF engine, and the controllers end to end.
add_test(NAME cli.control_stick_slip COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_control.sh"
                                             "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
