drillsim_add_plugin(torque_drag SOURCES torque_drag.cpp torque_drag_setup.cpp well/trajectory.cpp well/survey.cpp
                    well/section_builder.cpp well/drillstring.cpp well/discretisation.cpp buckling/buckling.cpp)
