drillsim_add_plugin(stationary_path_integration SOURCES stationary_path_integration.cpp
                    LIBRARIES model_path_integration_engine model_engine path_integration_engine)
