# monte_carlo's event_statistics against the chapter solver's on seed chapter 4's base case: the key set and two means
# (tests/models/event_statistics_monte_carlo.sh).
add_test(NAME cli.monte_carlo.event_statistics
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/event_statistics_monte_carlo.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
