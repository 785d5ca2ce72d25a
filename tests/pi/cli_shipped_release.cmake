# The shipped chapter-4 configs' release sub-steps put the PI's t2 moments on the fine reference (docs/path-integration.md
# 6.5). Coulomb about 2 s; the exponential law's slower slip stage makes its twin `long:`.
add_test(NAME pi.shipped_release_coulomb
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/test_pi_shipped_release.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}" configs/ch4_sdof_stick_slip.toml coulomb)
add_test(NAME long:pi.shipped_release_exponential
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/test_pi_shipped_release.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}" configs/ch4_sdof_stick_slip_exponential.toml exponential
                 --set solver.substeps=1)  # the 150-cell grid resolves one step per interval; t2 is the window's
# The PI's random-mu1 limit: a warning where the friction law's slip friction depends on mu1 (0.2 s).
add_test(NAME pi.random_mu1_law_warning
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/test_pi_random_mu1_law_warning.sh" "${PROJECT_BINARY_DIR}/bin/drillsim"
                 "${PROJECT_SOURCE_DIR}")
