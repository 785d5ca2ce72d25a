drillsim_add_model_code(path_integration_engine SOURCES engine/grid.cpp engine/transition.cpp engine/path_integrator.cpp)
drillsim_add_plugin(path_integration SOURCES path_integration.cpp sdof_slip.cpp
                    LIBRARIES path_integration_engine stick_slip_engine)
