# Well trajectory, survey, drillstring sections, discretisation, buckling and the torque-drag setup from a
# config (torque_drag, friction_calibration, the [drag] tests, bench_torque_drag).
drillsim_add_model_code(torque_drag_well
  SOURCES torque_drag_setup.cpp trajectory.cpp survey.cpp section_builder.cpp drillstring.cpp discretisation.cpp
          buckling.cpp)
target_include_directories(torque_drag_well PUBLIC "${PROJECT_SOURCE_DIR}")
