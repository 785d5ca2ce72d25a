# monte_carlo through each time integrator of its [integrator] slot (tests/models/integrator_benchmarks.sh), against
# exact values written here, each bound K standard errors (K = 4: a 1-in-16 000 miss for a correct scheme) plus the
# scheme's step bias (relative; docs/benchmarks.md section 8 derives them).
#   linear oscillator, m = 1, omega = 2 pi, zeta = 0.05, S0 = 0.01: E[x^2] = pi S0 / (2 zeta omega^3) = 1.266514e-3 m^2,
#     E[v^2] = pi S0 / (2 zeta omega) = 0.05 m^2/s^2. Bias of E[x^2] at omega dt = 0.0126, from each recursion's exact
#     discrete stationary variance: central difference +3.95e-5, Newmark -3.95e-5, Heun -3.5e-5, Euler-Maruyama
#     +3.95e-5 (bound 1e-4); of E[v^2]: -6.3e-4, -6.7e-4, -3.5e-5, +6.7e-4 (bound 1e-3).
#   Duffing, m = k = 1, c = 0.5, eps = 1, S0 = 0.08: exact E[x^2] = 0.290706 (the Fokker-Planck density's quadrature,
#     docs/benchmarks.md section 1), E[v^2] = pi S0 / (c m) = 0.502655; bias bound 1e-3 (the linearised estimate
#     (omega dt)^2 / 4 at the hardened omega ~ 1.4 rad/s is 5e-5; the velocity's zeta omega dt ~ 2.5e-3 / 2).
set(integrator_script "${CMAKE_CURRENT_LIST_DIR}/integrator_benchmarks.sh")
set(integrator_args "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
foreach(integrator central_difference newmark stochastic_heun euler_maruyama)
  add_test(NAME benchmarks.integrator.linear_oscillator.${integrator}
           COMMAND bash "${integrator_script}" ${integrator_args} linear_oscillator_central_difference
                   "--set integrator.plugin=\\\"${integrator}\\\""
                   displacement.second_moment_m2~1.266514e-3~1e-4=4 rate.second_moment_m2_per_s2~0.05~1e-3=4)
endforeach()
foreach(integrator newmark central_difference)
  add_test(NAME long:benchmarks.integrator.duffing.${integrator}
           COMMAND bash "${integrator_script}" ${integrator_args} duffing_newmark
                   "--set integrator.plugin=\\\"${integrator}\\\""
                   displacement.second_moment_m2~0.290706~1e-3=4 rate.second_moment_m2_per_s2~0.502655~3e-3=4)
endforeach()
# The pendulum comparisons are "long:" tests (Release only; 12-24 s each under the sanitizers, which see the same
# structural stepping with a friction contact in benchmarks.integrator.threads.pendulum_friction_central_difference).
# A friction contact (the pendulum's bit, velocity-weakening law, white noise on the bit): no closed form, so the
# central difference (friction implicit at t_k) against stochastic Heun (friction explicit), each estimate's SE
# combined, K = 4. Halving dt moved each estimate of either scheme by at most 1.1 SE, the sampling noise of two
# runs on different paths (docs/benchmarks.md section 8): no step bias is resolved at this sample size.
add_test(NAME long:benchmarks.integrator.pendulum_friction.central_difference_vs_heun
         COMMAND bash "${integrator_script}" ${integrator_args} pendulum_friction_central_difference "" --against
                 "--set integrator.plugin=\\\"stochastic_heun\\\"" rate.mean_rad_per_s=4
                 rate.second_moment_rad2_per_s2=4 rate.negative_probability=4)
# The same pendulum with its top at a prescribed speed Omega = 0.3 rad/s (the integrator steps the free DOF, loaded
# by -K Omega t - C Omega): the bit's stationary mean speed is exactly Omega, since the twist stays bounded; no step
# bias in a mean speed (each scheme's discrete twist stays bounded too), so 4 SE alone.
foreach(integrator central_difference newmark)
  add_test(NAME long:benchmarks.integrator.pendulum_prescribed_speed.${integrator}
           COMMAND bash "${integrator_script}" ${integrator_args} pendulum_friction_central_difference
                   "--set model.top_drive=speed --set model.top_speed=0.3 --set integrator.plugin=\\\"${integrator}\\\""
                   rate.mean_rad_per_s~0.3~0=4)
endforeach()
add_test(NAME long:benchmarks.integrator.pendulum_prescribed_speed.central_difference_vs_heun
         COMMAND bash "${integrator_script}" ${integrator_args} pendulum_friction_central_difference
                 "--set model.top_drive=speed --set model.top_speed=0.3" --against
                 "--set model.top_drive=speed --set model.top_speed=0.3 --set integrator.plugin=\\\"stochastic_heun\\\""
                 rate.second_moment_rad2_per_s2=4 rate.negative_probability=4)
# Reproducibility: the structural path's summary.json is bit-identical for 1 and 2 threads (and so block layouts).
foreach(config linear_oscillator_central_difference duffing_newmark pendulum_friction_central_difference)
  add_test(NAME benchmarks.integrator.threads.${config}
           COMMAND bash "${integrator_script}" ${integrator_args} ${config}
                   "--set solver.samples=64 --set solver.duration=30" --threads)
endforeach()
