# The sampler is shared with statistical_linearisation (its optional Monte Carlo beside SN), the tests and the bench.
drillsim_add_model_code(axial_torsional_sampler SOURCES engine/newmark_sampler.cpp engine/monte_carlo_study.cpp)
drillsim_add_plugin(axial_torsional_monte_carlo SOURCES axial_torsional_monte_carlo.cpp
                    LIBRARIES axial_torsional_sampler stochastic_newmark_engine)
