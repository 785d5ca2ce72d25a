drillsim_add_plugin(statistical_linearisation SOURCES statistical_linearisation.cpp
                    LIBRARIES stochastic_newmark_engine axial_torsional_sampler)
