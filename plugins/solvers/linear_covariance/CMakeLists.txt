# Links the shared model engine of monte_carlo (model_engine: any ElementModel as ODEs, the exact references).
drillsim_add_plugin(linear_covariance SOURCES linear_covariance.cpp LIBRARIES model_engine)
