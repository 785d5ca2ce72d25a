drillsim_add_plugin(model_path_integration SOURCES model_path_integration.cpp phase_maps.cpp leave_stick.cpp
                    static_friction.cpp diagnostics.cpp
                    LIBRARIES model_path_integration_engine model_engine path_integration_engine
                              reference_cycle_keys_engine stick_slip_engine)
