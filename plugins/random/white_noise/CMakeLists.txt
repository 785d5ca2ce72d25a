drillsim_add_plugin(white_noise SOURCES white_noise.cpp)
