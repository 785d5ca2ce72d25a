drillsim_add_plugin(pi_speed SOURCES pi_speed.cpp LIBRARIES control_engine)
