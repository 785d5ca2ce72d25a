# gaussian_closure and stationary_path_integration with a constant-cutting-torque bit-rock contact against
# monte_carlo, and the refusal of a periodic one (tests/models/bit_rock_stationary.sh). The path integration's
# Richardson comparison and the closure against a fresh monte_carlo run are "long:" (~30 s and ~7 s); their short
# twins step the PI 10 times and compare the closure with the stored Monte Carlo values.
foreach(part refusals closure_short path_integration_short)
  add_test(NAME cli.bit_rock_stationary.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_stationary.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
foreach(part closure path_integration)
  add_test(NAME long:cli.bit_rock_stationary.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_stationary.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
