# The shared model engine of monte_carlo / linear_covariance (plugins/solvers/monte_carlo/engine), called directly.
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES model_engine)
