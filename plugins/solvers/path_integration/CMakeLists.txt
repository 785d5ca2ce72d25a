# The single-DOF equations and the deterministic reference cycle are the Monte Carlo solver's own sources, so
# both solvers integrate the same model and mark the same instants (docs/stick-slip.md).
drillsim_add_plugin(path_integration
                    SOURCES path_integration.cpp sdof_slip.cpp engine/grid.cpp engine/transition.cpp
                            engine/path_integrator.cpp ../stick_slip_monte_carlo/sdof_system.cpp
                            ../stick_slip_monte_carlo/block_simulation.cpp ../stick_slip_monte_carlo/reference_cycle.cpp)
