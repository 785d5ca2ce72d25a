drillsim_add_plugin(axial_torsional_monte_carlo SOURCES axial_torsional_monte_carlo.cpp
                    LIBRARIES axial_torsional_sampler stochastic_newmark_engine)
