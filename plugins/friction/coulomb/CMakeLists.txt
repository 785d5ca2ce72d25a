drillsim_add_plugin(coulomb SOURCES coulomb.cpp)
