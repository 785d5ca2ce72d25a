# Seed chapter 3's FEM study composed in monte_carlo against torsional_monte_carlo (tests/models/
# fem_composed_monte_carlo.sh): each part about 1 s in Release.
foreach(part deterministic refusals)
  add_test(NAME cli.fem_composed_monte_carlo.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/fem_composed_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
