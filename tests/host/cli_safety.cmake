# Results folders, checkpoints and plugin folders that never lose data or mix runs (issue 13, items 3, 4, 10).
set(safety_fixtures "${PROJECT_BINARY_DIR}/tests/fixtures")
# Libraries whose drillsim_plugin_info has the wrong shape, one folder each (see wrong_shape_plugin.cpp).
foreach(shape IN ITEMS 1 2 3)
  set(target fixture_wrong_shape_${shape})
  drillsim_add_plugin(${target} SOURCES ${CMAKE_CURRENT_LIST_DIR}/fixtures/wrong_shape_plugin.cpp
                      OUTPUT_DIRECTORY "${safety_fixtures}/wrong_shape_${shape}")
  target_compile_definitions(${target} PRIVATE DRILLSIM_FIXTURE_SHAPE=${shape})
  add_dependencies(drillsim_tests ${target})
endforeach()
# A plugin folder with an ordinary shared library (stray.so) and a text file named x.so: neither may be opened.
add_library(fixture_stray_library MODULE ${CMAKE_CURRENT_LIST_DIR}/fixtures/stray_library.cpp)
set_target_properties(fixture_stray_library PROPERTIES PREFIX "" OUTPUT_NAME stray
                                                       LIBRARY_OUTPUT_DIRECTORY "${safety_fixtures}/stray")
add_dependencies(drillsim_tests fixture_stray_library)
file(MAKE_DIRECTORY "${safety_fixtures}/stray")
file(WRITE "${safety_fixtures}/stray/x.so" "a text file named like a library, in a plugin folder\n")
# A writer that signals its own process, or fails, while it writes (only when DRILLSIM_FIXTURE_WRITER is set).
drillsim_add_plugin(fixture_signalling_writer SOURCES ${CMAKE_CURRENT_LIST_DIR}/fixtures/signalling_writer.cpp
                    OUTPUT_DIRECTORY "${safety_fixtures}/signalling_writer")
add_dependencies(drillsim_tests fixture_signalling_writer)

foreach(scenario IN ITEMS force_refuses_what_drillsim_did_not_write unique_default_names same_out_never_mixed
                          failed_run_removes_partial sigterm_like_sigint signal_while_writing checkpoint_bit_flips
                          checkpoint_foreign_blocks resume_case_refused stray_libraries_ignored
                          set_plugins_paths_refused)
  add_test(NAME cli.${scenario}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/cli_safety.sh" ${scenario} "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" "${safety_fixtures}")
  set_tests_properties(cli.${scenario} PROPERTIES TIMEOUT 600)
endforeach()
