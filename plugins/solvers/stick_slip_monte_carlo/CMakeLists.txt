drillsim_add_plugin(stick_slip_monte_carlo SOURCES stick_slip_monte_carlo.cpp phase_density.cpp
                    LIBRARIES stick_slip_engine)
