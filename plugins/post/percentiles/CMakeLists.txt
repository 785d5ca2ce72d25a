drillsim_add_plugin(percentiles SOURCES percentiles.cpp)
