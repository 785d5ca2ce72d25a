drillsim_add_plugin(monte_carlo SOURCES monte_carlo.cpp leave_stick.cpp LIBRARIES model_engine)
