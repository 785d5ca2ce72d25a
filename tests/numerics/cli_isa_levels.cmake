# Each instruction-set level forced by DRILLSIM_ISA gives the same bits from every vectorised kernel (the block
# normals and the banded kernels); an unknown level, one beyond the CPU, and the old variable name are refused.
add_executable(isa_level_probe "${CMAKE_CURRENT_LIST_DIR}/isa_level_probe.cpp")
target_link_libraries(isa_level_probe PRIVATE drillsim::numerics drillsim_warnings)
add_test(NAME numerics.isa_levels_bit_identical
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/isa_levels.sh" "$<TARGET_FILE:isa_level_probe>")
# 77: fewer than two levels on this CPU, so nothing to compare (the script says which are missing).
set_tests_properties(numerics.isa_levels_bit_identical PROPERTIES SKIP_RETURN_CODE 77)
