# A prescribed top speed through the Gaussian closure (docs/benchmarks.md, section 9). The linear driven pendulum
# (frictionless bit) against its exact transient with the drive's ramp (Van Loan): RK4's error, ~1e-12 measured,
# bound 1e-6, on the bit's mean angle and speed and both variances at the 5 instants.
set(prescribed_checks "")
foreach(k RANGE 0 4)
  list(APPEND prescribed_checks transient.${k}.displacement.variance_relative_error=1e-6
       transient.${k}.rate.variance_relative_error=1e-6 transient.${k}.displacement.mean_rad_relative_error=1e-6
       transient.${k}.rate.mean_rad_per_s_relative_error=1e-6)
endforeach()
add_test(NAME benchmarks.pendulum_prescribed_speed_transient
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/benchmarks.sh" "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}"
                 pendulum_prescribed_speed_transient ${prescribed_checks})
# The driven friction pendulum's stationary closure (relative to the drift) against monte_carlo, bounded by its
# measured error within 4 SE (tests/models/prescribed_speed_benchmark.sh).
add_test(NAME long:benchmarks.pendulum_friction_prescribed_speed_stationary
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/prescribed_speed_benchmark.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
# What still cannot run with a prescribed speed: refused by check and run, exit 2, located, naming what would serve.
foreach(scenario stationary_reference controller driven_response exact_with_friction)
  add_test(NAME check.gaussian_closure_prescribed_speed.${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/prescribed_speed_check.sh" ${scenario}
                   "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
endforeach()
