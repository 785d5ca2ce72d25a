# monte_carlo's contact_model = "stick_slip" and [controller] through the structural integrators (central difference,
# Newmark) against stochastic Heun and the chapter-4 single-DOF engine (tests/models/structural_stick_slip.sh).
# The comparisons run 60 s of the pendulum at dt = 2 ms per case (5-9 s each in Release): "long:" tests. Their short
# twin for the sanitizer stage is the layout part (the same stepping with stick events and a controller-free drive,
# bit-identical over thread counts and sample blocks), the check refusals, and random_friction (per-sample
# coefficients equal to the law's give the law's run bit for bit; the statistical CD / Newmark vs Heun comparison of
# random coefficients, 8.5 s under the sanitizers, is long:cli.structural_stick_slip.random_friction_statistics).
foreach(part deterministic noise controller random_friction_statistics)
  add_test(NAME long:cli.structural_stick_slip.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/structural_stick_slip.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
foreach(part layout refusals random_friction)
  add_test(NAME cli.structural_stick_slip.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/structural_stick_slip.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
