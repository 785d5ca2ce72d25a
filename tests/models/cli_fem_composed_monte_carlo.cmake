# Seed chapter 3's FEM study composed in monte_carlo against torsional_monte_carlo (tests/models/
# fem_composed_monte_carlo.sh): each part about 1 s in Release. The random bit torque's comparison (20 samples x
# 200,000 steps of the composed path, ~6 s) is long:, its twin (4 samples, 14 s) runs under the sanitizers.
foreach(part deterministic refusals random_short)
  add_test(NAME cli.fem_composed_monte_carlo.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/fem_composed_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
add_test(NAME long:cli.fem_composed_monte_carlo.random
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/fem_composed_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}" random)
