drillsim_add_plugin(moments SOURCES moments.cpp)
