# Every config in configs/ and examples/ (found when the test runs): `drillsim check` on each, and a smoke run of
# each with the reduced settings of reduced_settings.txt in two shards (ctest -j2 runs them side by side).
add_test(NAME long:configs.check COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/check_configs.sh" check
                                    "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
foreach(shard IN ITEMS 0 1)
  add_test(NAME configs.smoke_${shard}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/check_configs.sh" smoke "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${shard} 2)
  set_tests_properties(configs.smoke_${shard} PROPERTIES TIMEOUT 900)
endforeach()
# The quickstart against var x = pi S0 / (2 zeta omega^3 m^2) and var v = pi S0 / (2 zeta omega m^2): two runs
# of 32000 samples, ~12 s in Release, so a "long:" test (the sanitizer pass runs the quickstart in
# cli.quickstart_exact).
add_test(NAME long:configs.quickstart_closed_form COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/quickstart_closed_form.sh"
                                                     "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
# Every sweep config's sweep.csv names a unit in every column (issue 17 item 6), a few seconds per config (a "long:"
# test: the sanitizer stage runs the same sweep code in configs.smoke_*, and 50 s of output checks there buy nothing); and,
# as a "long:" test, its plots with labelled axes and no gnuplot warning (item 4), for one sweep config per family
# (sweep_outputs.sh says why; a ch4 sweep draws about 200 plots).
add_test(NAME long:configs.sweep_units COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/sweep_outputs.sh" units
                                          "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
set_tests_properties(long:configs.sweep_units PROPERTIES TIMEOUT 600)
add_test(NAME long:configs.sweep_plots COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/sweep_outputs.sh" plots
                                               "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
# COST: the longest test of the suite (about 2 min on two idle cores) starts first, so a fresh build's ctest, which has
# no timing history yet, does not leave it running alone at the end.
set_tests_properties(long:configs.sweep_plots PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 3600 COST 1000)
