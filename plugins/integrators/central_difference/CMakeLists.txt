drillsim_add_plugin(central_difference SOURCES central_difference.cpp)
# The sweeps have one copy per instruction-set level (central_difference_kernels.inc), compiled without contraction.
drillsim_isa_copies(central_difference.cpp)
