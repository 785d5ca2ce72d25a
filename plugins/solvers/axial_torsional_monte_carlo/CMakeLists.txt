drillsim_add_plugin(axial_torsional_monte_carlo
  SOURCES axial_torsional_monte_carlo.cpp
          engine/newmark_sampler.cpp
          engine/monte_carlo_study.cpp
          ../statistical_linearisation/engine/newmark_step.cpp
          ../statistical_linearisation/engine/stochastic_newmark.cpp
          ../statistical_linearisation/engine/bit_system.cpp
          ../statistical_linearisation/engine/bit_linearisation.cpp
          ../statistical_linearisation/engine/study.cpp)
