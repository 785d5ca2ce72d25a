# Adaptive stopping end to end on the quickstart (--set overrides, reproducibility, max_samples, bad names).
add_test(NAME long:cli.adaptive_quickstart COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_adaptive.sh"
                                              "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
