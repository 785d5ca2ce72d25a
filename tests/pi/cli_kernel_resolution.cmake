# `check` refuses or warns a path-integration step whose x-kernel the grid cannot resolve (docs/path-integration.md
# 8.1); the shipped configs pass.
add_test(NAME pi.kernel_resolution_check
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/kernel_resolution.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
