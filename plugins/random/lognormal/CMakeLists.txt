drillsim_add_plugin(lognormal SOURCES lognormal.cpp)
