drillsim_add_model_code(stick_slip_engine SOURCES sdof_system.cpp block_simulation.cpp reference_cycle.cpp)
drillsim_add_plugin(stick_slip_monte_carlo SOURCES stick_slip_monte_carlo.cpp phase_density.cpp
                    LIBRARIES stick_slip_engine)
