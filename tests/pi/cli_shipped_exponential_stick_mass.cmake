# The shipped exponential-law config's PI t13 stick mass on the independent fine reference (docs/path-integration.md
# 6.5): about 13 s of CPU (substeps = 2 on the narrowed 220 x 240 grid), so `long:`; its twin checks that the shipped
# settings pass the kernel-resolution rule of section 8.1 without a warning (0.1 s, any build).
add_test(NAME long:pi.shipped_exponential_stick_mass
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/test_pi_shipped_exponential_stick_mass.sh"
                 "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
add_test(NAME pi.shipped_exponential_settings
         COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/test_pi_shipped_exponential_settings.sh"
                 "${PROJECT_BINARY_DIR}/bin/drillsim" "${PROJECT_SOURCE_DIR}")
