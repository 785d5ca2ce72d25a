# Pure single-DOF stick-slip code the [sdof] tests call directly (compiled once, in the plugins' folders).
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES sdof_geometry stick_slip_engine)
