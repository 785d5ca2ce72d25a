# Loader fixtures: plugins that must be refused, each in its own folder so a config can point at it.
set(fixture_root "${PROJECT_BINARY_DIR}/tests/fixtures")
foreach(field IN ITEMS 1 2 3 4)
  set(name_1 abi_version)
  set(name_4 old_abi_version)
  set(name_2 eigen_align)
  set(name_3 cxx11_abi)
  set(target fixture_incompatible_${name_${field}})
  drillsim_add_plugin(${target} SOURCES ${CMAKE_CURRENT_LIST_DIR}/fixtures/incompatible_plugin.cpp
                      OUTPUT_DIRECTORY "${fixture_root}/${name_${field}}")
  target_compile_definitions(${target} PRIVATE DRILLSIM_FIXTURE_FIELD=${field})
  add_dependencies(drillsim_tests ${target})
endforeach()
drillsim_add_plugin(fixture_duplicate SOURCES ${CMAKE_CURRENT_LIST_DIR}/fixtures/duplicate_plugin.cpp
                    OUTPUT_DIRECTORY "${fixture_root}/duplicate")
add_dependencies(drillsim_tests fixture_duplicate)
file(MAKE_DIRECTORY "${fixture_root}/not_a_library")
string(REPEAT "this is not an ELF file, only text named like a library.\n" 8 garbage_text)
file(WRITE "${fixture_root}/not_a_library/garbage.drillsim.so" "${garbage_text}")
target_compile_definitions(drillsim_tests PRIVATE DRILLSIM_FIXTURE_DIR="${fixture_root}")

# End-to-end scenarios of the command line (exit codes, messages, atomic results, reproducibility).
foreach(scenario IN ITEMS misspelled_key exit_codes threads_identical existing_dir_refused failed_run_leaves_nothing
                          set_override quickstart_exact plugins_json interrupt_leaves_nothing)
  add_test(NAME cli.${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_scenarios.sh" ${scenario} "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}")
endforeach()
# Scale-out: MPI ranks (skipped, with the reason printed, when MPI is not built in or mpirun is missing) and
# checkpoint/resume, each against the single, uninterrupted process.
foreach(scenario IN ITEMS mpi_ch4_identical mpi_ch6_identical mpi_sweep_points_identical mpi_failure_stops_all_ranks
                          resume_after_kill resume_refusals)
  add_test(NAME cli.${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_scale_out.sh" ${scenario} "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.${scenario} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endforeach()
# Style: clang-format clean (skipped, with the reason printed, where clang-format is missing).
add_test(NAME style.clang_format COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/check_format.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(style.clang_format PROPERTIES SKIP_RETURN_CODE 77)
