drillsim_add_plugin(histogram SOURCES histogram.cpp)
