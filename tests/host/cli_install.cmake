# Install drillsim to a temporary prefix, build the third-party examples against it out of tree, and run studies
# with the examples' plugins from the installed executable (no host rebuild). Not in sanitizer builds: the
# examples are ordinary Release builds of someone else's project.
if(NOT DRILLSIM_SANITIZE)
  add_test(NAME cli.third_party_plugin_from_installed_prefix
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/third_party_example.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.third_party_plugin_from_installed_prefix PROPERTIES TIMEOUT 600)
  # examples/third_party_model: an element model out of tree, run by monte_carlo against its exact density.
  add_test(NAME examples.third_party_model_from_installed_prefix
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/third_party_model.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(examples.third_party_model_from_installed_prefix PROPERTIES TIMEOUT 600
                       LABELS "install;examples")
endif()
