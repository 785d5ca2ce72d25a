drillsim_add_model_code(torsional_fem_engine SOURCES string_setup.cpp block_run.cpp)
drillsim_add_plugin(torsional_monte_carlo SOURCES torsional_monte_carlo.cpp response_outputs.cpp
                    LIBRARIES torsional_fem_engine)
target_link_libraries(torsional_fem_engine PUBLIC control_engine)  # engines/control/drive_attachment.hpp
# BlockSimulation::step has an AVX-512F clone, and AVX-512F brings FMA: without contraction every clone gives the
# same bits.
set_source_files_properties(block_run.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
