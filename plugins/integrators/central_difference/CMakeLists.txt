drillsim_add_plugin(central_difference SOURCES central_difference.cpp)
# The banded sweeps have an AVX-512F clone, and AVX-512F brings FMA: no contraction, so every clone gives the same bits.
set_source_files_properties(central_difference.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
