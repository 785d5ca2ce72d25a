drillsim_add_plugin(stick_slip_monte_carlo SOURCES stick_slip_monte_carlo.cpp sdof_system.cpp block_simulation.cpp
                    reference_cycle.cpp phase_density.cpp)
