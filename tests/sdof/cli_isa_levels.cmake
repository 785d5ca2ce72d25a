# The ch4 Monte Carlo gives the same bytes at every instruction-set level DRILLSIM_ISA forces (its step kernels
# and the block normals have one copy per level); 77: fewer than two levels on this CPU.
add_test(NAME sdof.isa_levels_bit_identical_ch4
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/isa_levels_ch4.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
set_tests_properties(sdof.isa_levels_bit_identical_ch4 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
