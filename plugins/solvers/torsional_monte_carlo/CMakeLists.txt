drillsim_add_model_code(torsional_fem_engine SOURCES string_setup.cpp block_run.cpp)
drillsim_add_plugin(torsional_monte_carlo SOURCES torsional_monte_carlo.cpp response_outputs.cpp
                    LIBRARIES torsional_fem_engine)
target_link_libraries(torsional_fem_engine PUBLIC control_engine)  # engines/control/drive_attachment.hpp
# The per-sample passes of a step have one copy per instruction-set level (block_run_kernels.inc), compiled without
# contraction so that every level gives the same bits.
drillsim_isa_copies(block_run.cpp)
