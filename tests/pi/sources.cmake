# The path-integration engine (pure numerics, no plugin boundary) the [pi] tests call directly.
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES path_integration_engine)
