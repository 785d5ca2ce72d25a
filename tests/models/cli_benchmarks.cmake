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
add_test(NAME benchmarks.friction_equation_monte_carlo
         COMMAND bash "${benchmark_script}" ${benchmark_args} friction_equation_monte_carlo
                 rate.mean_rad_per_s_z=4 rate.negative_probability_z=4 rate.second_moment_rad2_per_s2_z=4)
