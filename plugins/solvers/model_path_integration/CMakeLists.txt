drillsim_add_plugin(model_path_integration SOURCES model_path_integration.cpp phase_maps.cpp static_friction.cpp diagnostics.cpp
                    LIBRARIES model_path_integration_engine model_engine path_integration_engine)
