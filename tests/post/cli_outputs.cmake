# What a run leaves for its reader, end to end: report.html in a headless chromium, results.h5 read back with
# h5dump, the stick-slip severity against the reference cycle (skipped, with the reason printed, only where chromium or h5dump is missing; .ci/setup installs both).
foreach(scenario IN ITEMS report_html_in_browser results_h5_metadata sweep_numbering severity_reference_cycle ch3_severity
                      severity_per_sample_ch4 pi_time_attributes trajectory_3d set_quoted_string)
  add_test(NAME cli.outputs_${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_outputs.sh" ${scenario} "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.outputs_${scenario} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
# The ch5 severity under noise is a 2000-sample statistical check (about 4 s in Release, 37 s under the sanitizers):
# a "long:" test, run in the Release stage only; the per-sample severity code it reads runs under the sanitizers in
# cli.outputs_severity_per_sample_ch4 and the ch5 smoke run.
add_test(NAME long:cli.outputs_severity_per_sample_ch5
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_outputs.sh" severity_per_sample_ch5 "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
set_tests_properties(long:cli.outputs_severity_per_sample_ch5 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
