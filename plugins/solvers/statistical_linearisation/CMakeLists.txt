drillsim_add_model_code(stochastic_newmark_engine
  SOURCES engine/newmark_step.cpp
          engine/stochastic_newmark.cpp
          engine/bit_system.cpp
          engine/bit_linearisation.cpp
          engine/study.cpp)
drillsim_add_plugin(statistical_linearisation SOURCES statistical_linearisation.cpp
                    LIBRARIES stochastic_newmark_engine axial_torsional_sampler)
