drillsim_add_plugin(drag_bit SOURCES drag_bit.cpp drag_bit_law.cpp)
