# The shared engine (any ElementModel as ODEs, the stochastic schemes, exact stationary references) is model code
# that linear_covariance and the tests link too; it moves to the engines/ layer once that exists.
drillsim_add_model_code(model_engine SOURCES engine/model_system.cpp engine/stationary_reference.cpp)
target_include_directories(model_engine PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/engine")
drillsim_add_plugin(monte_carlo SOURCES monte_carlo.cpp LIBRARIES model_engine)
