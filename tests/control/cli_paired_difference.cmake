# Paired standard errors of the difference maps of a [cases] sweep (tests/control/cli_paired_difference.sh).
add_test(NAME cli.control_paired_difference COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_paired_difference.sh"
                                                    "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
