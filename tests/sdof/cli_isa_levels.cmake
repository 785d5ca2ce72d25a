# The ch4 Monte Carlo gives the same bytes at every instruction-set level DRILLSIM_ISA forces (its step kernels
# and the block normals have one copy per level); 77: fewer than two levels on this CPU. random_mu1: per-sample
# static friction and the white noise, so stick, slip, bridge draws and reflections all occur in 300 samples x 3
# cycles (deterministic_mu1 shares every code path but the per-sample mu1).
add_test(NAME sdof.isa_levels_bit_identical_ch4
         COMMAND bash "${PROJECT_SOURCE_DIR}/tests/support/isa_levels_cli.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}/configs/ch4_sdof_stick_slip.toml" --case random_mu1 --set solver.samples=300
                 --set solver.cycles=3 --set "output.writers=[\"csv\"]" --threads 2)
set_tests_properties(sdof.isa_levels_bit_identical_ch4 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
