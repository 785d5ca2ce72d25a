drillsim_add_plugin(monte_carlo SOURCES monte_carlo.cpp leave_stick.cpp phase_maps.cpp LIBRARIES model_engine reference_cycle_keys_engine
                    stick_slip_engine)
