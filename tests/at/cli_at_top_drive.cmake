# The ch5 axial-torsional string's top drive: check's refusals (tests/at/cli_at_top_drive.sh).
add_test(NAME cli.at_top_drive COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_at_top_drive.sh"
                                       "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
