# monte_carlo's phase maps against the chapter solver and in [[compare]] with path integration
# (tests/models/phase_maps_monte_carlo.sh); each part about a second in Release.
foreach(part chapter outside refusals compare)
  add_test(NAME cli.phase_maps_monte_carlo.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/phase_maps_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
