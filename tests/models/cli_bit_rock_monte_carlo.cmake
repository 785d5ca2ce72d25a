# monte_carlo with a bit-rock contact on seed chapter 4's model against the chapter solver stick_slip_monte_carlo
# (tests/models/bit_rock_monte_carlo.sh). The comparisons are "long:" (Release only: 2000 samples at dt = 0.5 ms for
# the noise part, four 60 s runs for the deterministic part); the layout and refusal parts are their short twins.
foreach(part deterministic noise random_mu1 slip_duration)
  add_test(NAME long:cli.bit_rock_monte_carlo.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
foreach(part layout refusals slip_phases)
  add_test(NAME cli.bit_rock_monte_carlo.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
