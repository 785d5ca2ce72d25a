# `check` refuses everything `run` would (tests/check/cli_check_rules.sh): one ctest per user mistake.
foreach(scenario IN ITEMS quickstart_dt_coarse quickstart_dt_typo quickstart_dt_above_duration quickstart_output_points
                          quickstart_memory sweep_points_typo ch5_output_instants quickstart_intensity_overflow ch3_unstable_dt ch3_output_interval
                          ch3_not_an_integrator ch4_kinetic_above_static ch4_cycles_overflow ch4_misspelt_role random_input_unread
                          ch4_kinetic_as_variable ch6_survey_problems ch6_string_longer_than_well
                          ch6_element_length_typo study_name set_paths set_per_case strict resolved_reruns_anywhere sl_outside_validity)
  add_test(NAME check.${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_check_rules.sh" ${scenario} "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}")
endforeach()
# A bounded mutation fuzzer over the shipped configs: check exits 0 or 2, never a signal (tests/check/fuzz_check.py).
# 300 mutations in the Release pass (about a minute); 25 others under the sanitizers, which skip "long:" tests (each
# sanitized check costs ~0.5 s: CI time).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME long:check.fuzz_shipped_configs
         COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_LIST_DIR}/fuzz_check.py" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}/configs" --mutations 300)
add_test(NAME check.fuzz_shipped_configs_short
         COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_LIST_DIR}/fuzz_check.py" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}/configs" --mutations 25 --seed 7 --timeout 120)
# A solver that passes validate() and fails while running: what a run that fails mid-way must leave behind.
drillsim_add_plugin(fixture_failing_solver SOURCES ${CMAKE_CURRENT_LIST_DIR}/fixtures/failing_solver.cpp
                    OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests/fixtures/failing_solver")
add_dependencies(drillsim_tests fixture_failing_solver)
