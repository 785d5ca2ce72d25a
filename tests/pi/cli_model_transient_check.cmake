# `check` refuses what the general transient path integration (model_path_integration) cannot serve, exit 2 at
# file:line naming what would, and applies the kernel-resolution rule; the shipped config passes.
add_test(NAME pi.model_transient_check
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/model_transient_check.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
