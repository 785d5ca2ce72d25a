# The shared model engine of monte_carlo / linear_covariance (engines/model), called directly.
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES model_engine)
