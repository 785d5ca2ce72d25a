drillsim_add_plugin(exponential SOURCES exponential.cpp)
