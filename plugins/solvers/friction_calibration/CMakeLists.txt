drillsim_add_model_code(friction_calibration_core SOURCES broomstick.cpp field_data.cpp least_squares.cpp posterior.cpp)
drillsim_add_plugin(friction_calibration SOURCES friction_calibration.cpp
                    LIBRARIES friction_calibration_core torque_drag_well)
