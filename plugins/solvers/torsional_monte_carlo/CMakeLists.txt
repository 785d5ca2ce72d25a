drillsim_add_model_code(torsional_fem_engine SOURCES string_setup.cpp block_run.cpp)
drillsim_add_plugin(torsional_monte_carlo SOURCES torsional_monte_carlo.cpp response_outputs.cpp
                    LIBRARIES torsional_fem_engine)
target_link_libraries(torsional_fem_engine PUBLIC control_engine)  # engines/control/drive_attachment.hpp
