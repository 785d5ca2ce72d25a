drillsim_add_plugin(rigid_rotor SOURCES rigid_rotor.cpp)
