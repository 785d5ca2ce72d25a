drillsim_add_plugin(path_integration SOURCES path_integration.cpp sdof_slip.cpp
                    LIBRARIES path_integration_engine stick_slip_engine)
