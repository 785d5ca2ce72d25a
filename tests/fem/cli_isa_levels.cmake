# The torsional FEM Monte Carlo (ch3: the central-difference sweeps and the step passes, one copy per instruction-set
# level) and the stochastic Newmark case of ch5 (the Newmark step and the covariance update, with a small Monte
# Carlo beside it) give the same bytes at every level DRILLSIM_ISA forces; 77: fewer than two levels on this CPU.
# Reduced settings: 40 samples (one group of 32 in the interleaved sweeps and a remainder of 8) over 4 s, with stick,
# slip and noise; the ch5 case over 200 steps (the run time is mostly the start of each run).
add_test(NAME fem.isa_levels_bit_identical_ch3
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/support/isa_levels_cli.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}/configs/ch3_torsional_fem.toml" --case w10_rad_s_random
                 --set solver.samples=40 --set solver.duration=4 --set solver.analysis_start=1
                 --set solver.leave_reference_time=3 --set solver.density_start=3 --set solver.density_end=4
                 --set "output.writers=[\"csv\"]" --threads 1)
add_test(NAME fem.isa_levels_bit_identical_ch5
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/support/isa_levels_cli.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}/configs/ch5_axial_torsional.toml" --case Fh0.807 --set solver.duration=0.04
                 --set solver.report_time=0.04 --set solver.output_interval=0.01 --set solver.monte_carlo_samples=20
                 --set "output.writers=[\"csv\"]" --threads 1)
set_tests_properties(fem.isa_levels_bit_identical_ch3 fem.isa_levels_bit_identical_ch5
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
