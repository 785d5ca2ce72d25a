# Pure model code the [drag] tests call directly (no export macro in these files).
list(APPEND DRILLSIM_TEST_EXTRA_SOURCES
     ${PROJECT_SOURCE_DIR}/plugins/drag/soft_string/soft_string_kernel.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/torque_drag_setup.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/trajectory.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/survey.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/section_builder.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/drillstring.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/discretisation.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/buckling/buckling.cpp)
