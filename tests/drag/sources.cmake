# Pure model code the [drag] tests call directly (compiled once, in the plugins' folders).
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES soft_string_model torque_drag_well)
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES friction_calibration_core)
