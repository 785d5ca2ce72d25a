drillsim_add_plugin(gaussian SOURCES gaussian.cpp)
