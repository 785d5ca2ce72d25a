# The shared model engine of monte_carlo / linear_covariance (engines/model), called directly.
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES model_engine)
# The general Gaussian closure is in model_engine; the general path integration (engines/model, over
# engines/path_integration) is its own object library.
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES model_path_integration_engine path_integration_engine)
