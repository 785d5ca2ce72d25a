drillsim_add_plugin(newmark SOURCES newmark.cpp)
