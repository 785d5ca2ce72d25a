drillsim_add_plugin(newmark SOURCES newmark.cpp)
drillsim_isa_copies(newmark.cpp)  # backward_and_update, one copy per instruction-set level
