# Install drillsim to a temporary prefix, build the third-party example against it out of tree, and run a
# study with the example's plugin from the installed executable (no host rebuild). Not in sanitizer builds:
# the example is an ordinary Release build of someone else's project.
if(NOT DRILLSIM_SANITIZE)
  add_test(NAME cli.third_party_plugin_from_installed_prefix
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/third_party_example.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.third_party_plugin_from_installed_prefix PROPERTIES TIMEOUT 600)
endif()
