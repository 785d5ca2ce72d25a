# The ch3 FEM string's top drive: check's refusals (tests/control/cli_fem_top_drive.sh).
add_test(NAME cli.control_fem_top_drive COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_fem_top_drive.sh"
                                                "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
