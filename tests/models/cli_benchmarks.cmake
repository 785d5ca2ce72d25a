# The exact benchmarks of configs/benchmarks/ as shipped (docs/benchmarks.md): z-scores within 4 (a 1-in-16 000
# miss for a correct solver, after the stated time-step biases), relative errors of exact methods at round-off.
set(benchmark_script "${CMAKE_CURRENT_LIST_DIR}/benchmarks.sh")
set(benchmark_args "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
add_test(NAME benchmarks.linear_oscillator_covariance
         COMMAND bash "${benchmark_script}" ${benchmark_args} linear_oscillator_covariance
                 displacement.variance_relative_error=1e-10 rate.variance_relative_error=1e-10)
add_test(NAME benchmarks.linear_oscillator_monte_carlo
         COMMAND bash "${benchmark_script}" ${benchmark_args} linear_oscillator_monte_carlo
                 displacement.second_moment_m2_z=4 rate.second_moment_m2_per_s2_z=4 displacement.mean_m_z=4)
add_test(NAME benchmarks.duffing_monte_carlo
         COMMAND bash "${benchmark_script}" ${benchmark_args} duffing_monte_carlo
                 displacement.second_moment_m2_z=4 rate.second_moment_m2_per_s2_z=4 displacement.negative_probability_z=4)
add_test(NAME long:benchmarks.friction_equation_monte_carlo
         COMMAND bash "${benchmark_script}" ${benchmark_args} friction_equation_monte_carlo
                 rate.mean_rad_per_s_z=4 rate.negative_probability_z=4 rate.second_moment_rad2_per_s2_z=4)
# Gaussian closure: the Duffing closure's closed form 0.275294 (printed to 6 digits: the bound is their rounding),
# its error against the exact E[x^2] (-0.053015), and the linear oscillator at round-off after one iteration.
add_test(NAME benchmarks.duffing_statistical_linearisation
         COMMAND bash "${benchmark_script}" ${benchmark_args} duffing_statistical_linearisation
                 displacement.second_moment_m2~0.275294=5e-7 displacement.second_moment_m2_relative_error~-0.053015=1e-6
                 rate.second_moment_m2_per_s2_relative_error=1e-12 closure.converged~1=0.5)
add_test(NAME benchmarks.linear_oscillator_statistical_linearisation
         COMMAND bash "${benchmark_script}" ${benchmark_args} linear_oscillator_statistical_linearisation
                 displacement.second_moment_m2_relative_error=1e-10 rate.second_moment_m2_per_s2_relative_error=1e-10
                 closure.iterations~1=0.5)
# Path integration: the O(tau) bias measured on grid-converged runs (docs/benchmarks.md, sections 1 and 2),
# with a margin of 1.5 to 3.
add_test(NAME benchmarks.friction_equation_path_integration
         COMMAND bash "${benchmark_script}" ${benchmark_args} friction_equation_path_integration
                 rate.mean_rad_per_s_relative_error=1.5e-3 rate.negative_probability_relative_error=6e-3
                 rate.second_moment_rad2_per_s2_relative_error=5e-4 pi.edge_density_over_peak=1e-12)
add_test(NAME long:benchmarks.duffing_path_integration
         COMMAND bash "${benchmark_script}" ${benchmark_args} duffing_path_integration
                 displacement.second_moment_m2_relative_error=1.5e-3 rate.second_moment_m2_per_s2_relative_error=1e-4
                 displacement.negative_probability_relative_error=1e-9 pi.outflow=1e-4)
# The friction equation through the closure: its own values (solved independently by bisection in
# tests/models/test_gaussian_closure.cpp) and the warning; its errors against the exact density are documented.
add_test(NAME benchmarks.friction_equation_statistical_linearisation
         COMMAND bash "${benchmark_script}" ${benchmark_args} friction_equation_statistical_linearisation
                 rate.mean_rad_per_s~0.1339609=2e-7 rate.second_moment_rad2_per_s2~0.0388807=2e-7
                 closure.warnings~1=0.5 closure.converged~1=0.5)
# The transient Gaussian closure (gaussian_closure, mode = "transient"; docs/benchmarks.md, section 7): a linear
# oscillator from a displaced rest against its exact transient (Van Loan) at 7 instants, RK4's error far below the
# 1e-6 bound; the Duffing oscillator against Monte Carlo at instants (4 SE plus the closure's bias bound) and its
# long-time value against the stationary closure (tests/models/transient_benchmark.sh).
set(transient_checks "")
foreach(k RANGE 0 6)
  list(APPEND transient_checks transient.${k}.displacement.variance_relative_error=1e-6
       transient.${k}.rate.variance_relative_error=1e-6 transient.${k}.displacement.mean_m_relative_error=1e-6)
endforeach()
add_test(NAME benchmarks.linear_oscillator_transient
         COMMAND bash "${benchmark_script}" ${benchmark_args} linear_oscillator_transient ${transient_checks})
add_test(NAME long:benchmarks.duffing_transient
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/transient_benchmark.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
