drillsim_add_plugin(csv SOURCES csv.cpp)
