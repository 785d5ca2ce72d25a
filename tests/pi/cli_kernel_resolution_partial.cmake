# `check` holds the partial steps to chapter 4's output_times and the 1-D first-order path integration to the
# kernel-resolution rule (docs/path-integration.md 8.1), just below and above each threshold.
add_test(NAME pi.kernel_resolution_partial_check
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/kernel_resolution_partial.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
