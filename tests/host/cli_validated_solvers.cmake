# `drillsim run` runs the solver objects `check` validated: monte_carlo's leave_stick cycle is searched once per case
# (tests/host/validated_solvers.sh; the host API's side is tests/host/test_validated_solvers.cpp).
add_test(NAME cli.leave_stick_searched_once
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/validated_solvers.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
