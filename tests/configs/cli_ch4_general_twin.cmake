# The shipped chapter-4 config against its general-solver twin: cases, keys, files and numbers at reduced settings
# (tests/configs/ch4_general_twin.sh).
add_test(NAME cli.ch4_general_twin COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/ch4_general_twin.sh"
                                           "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
