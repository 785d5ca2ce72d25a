# The chapter-4 deterministic cycle's keys in monte_carlo and model_path_integration with initial_state =
# "leave_stick" against the chapter solvers' (tests/models/leave_stick_reference_cycle.sh; reduced settings).
foreach(part monte_carlo path_integration refusals)
  add_test(NAME cli.leave_stick_reference_cycle.${part}
           COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/leave_stick_reference_cycle.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                   "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
