# What a run leaves for its reader, end to end: report.html in a headless chromium, results.h5 read back with
# h5dump, the stick-slip severity against the reference cycle (skipped, with the reason printed, only where chromium or h5dump is missing; .ci/setup installs both).
foreach(scenario IN ITEMS report_html_in_browser results_h5_metadata sweep_numbering severity_reference_cycle ch3_severity
                      severity_per_sample_ch4 severity_per_sample_ch5 pi_time_attributes trajectory_3d set_quoted_string)
  add_test(NAME cli.outputs_${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_outputs.sh" ${scenario} "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.outputs_${scenario} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
