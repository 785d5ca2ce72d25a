# gaussian_closure and stationary_path_integration with a constant-cutting-torque bit-rock contact against
# monte_carlo, and the refusal of a periodic one (tests/models/bit_rock_stationary.sh). The path integration's
# Richardson comparison is "long:" (two 2-D runs, ~30 s); its short twin steps 10 times.
foreach(part refusals closure path_integration_short)
  add_test(NAME cli.bit_rock_stationary.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_stationary.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
add_test(NAME long:cli.bit_rock_stationary.path_integration
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_stationary.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}" path_integration)
