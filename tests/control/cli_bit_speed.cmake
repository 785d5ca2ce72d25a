# A speed loop on the delayed bit speed: linear check against the closed form and the Monte Carlo onset in the delay.
# The onset's Monte Carlo delay grid is the Release pass's (long:); the closed form and the refusals run in both.
add_test(NAME cli.control_bit_speed COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_bit_speed.sh"
                                            "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}" short)
add_test(NAME long:cli.control_bit_speed.delay_onset
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_bit_speed.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}" onset)
