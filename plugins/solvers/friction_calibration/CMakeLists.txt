drillsim_add_model_code(friction_calibration_core SOURCES broomstick.cpp field_data.cpp least_squares.cpp posterior.cpp)
# broomstick.hpp includes the well engine's headers (usage requirements only: the objects come from the direct link).
target_link_libraries(friction_calibration_core PUBLIC torque_drag_well)
drillsim_add_plugin(friction_calibration SOURCES friction_calibration.cpp
                    LIBRARIES friction_calibration_core torque_drag_well)
