drillsim_add_plugin(statistical_linearisation
  SOURCES statistical_linearisation.cpp
          engine/newmark_step.cpp
          engine/stochastic_newmark.cpp
          engine/bit_system.cpp
          engine/bit_linearisation.cpp
          engine/study.cpp
          ../axial_torsional_monte_carlo/engine/newmark_sampler.cpp
          ../axial_torsional_monte_carlo/engine/monte_carlo_study.cpp)
