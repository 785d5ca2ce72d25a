# A speed loop on the delayed bit speed: linear check against the closed form and the Monte Carlo onset in the delay.
add_test(NAME cli.control_bit_speed COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_bit_speed.sh"
                                            "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
