# monte_carlo's leave_stick start and marked instants against the chapter solver (tests/models/leave_stick_monte_carlo.sh).
# The comparisons are "long:" (Release only: 2000 samples of each solver); start, refusals and steady
# (steady_rotation with a bit-rock contact) and located (the deterministic cycle at 6 ms) are short.
foreach(part deterministic random_mu1 start refusals steady located)
  set(name cli.leave_stick_monte_carlo.${part})
  if(part STREQUAL "deterministic" OR part STREQUAL "random_mu1")
    set(name long:${name})
  endif()
  add_test(NAME ${name} COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/leave_stick_monte_carlo.sh"
                                "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}" ${part})
endforeach()
