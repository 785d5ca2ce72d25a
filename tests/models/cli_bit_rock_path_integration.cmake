# model_path_integration's stick line for a one-DOF second-order model (sdof_torsional's bit-rock contact) against the
# chapter solver path_integration on the same grid (tests/models/bit_rock_path_integration.sh; about 1.5 s; the random-mu1 part 0.9 s CPU).
add_test(NAME cli.bit_rock_path_integration
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/bit_rock_path_integration.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
