drillsim_add_model_code(torque_drag_well
  SOURCES torque_drag_setup.cpp well/trajectory.cpp well/survey.cpp well/section_builder.cpp well/drillstring.cpp
          well/discretisation.cpp buckling/buckling.cpp)
drillsim_add_plugin(torque_drag SOURCES torque_drag.cpp LIBRARIES torque_drag_well)
