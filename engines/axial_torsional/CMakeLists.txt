# Chapter-5 axial-torsional engine: the Newmark step, stochastic Newmark (SN), the bit linearisation and
# static state (stochastic_newmark_engine), and the Monte Carlo sampler beside SN (axial_torsional_sampler).
# statistical_linearisation and axial_torsional_monte_carlo link both.
drillsim_add_model_code(stochastic_newmark_engine
  SOURCES newmark_step.cpp
          stochastic_newmark.cpp
          bit_system.cpp
          bit_linearisation.cpp
          study.cpp)
target_include_directories(stochastic_newmark_engine PUBLIC "${PROJECT_SOURCE_DIR}")
drillsim_add_model_code(axial_torsional_sampler SOURCES newmark_sampler.cpp sampler_kernels.cpp monte_carlo_study.cpp)
target_include_directories(axial_torsional_sampler PUBLIC "${PROJECT_SOURCE_DIR}")
# The controller wiring both FEM solvers share (engines/control/drive_attachment.hpp).
target_link_libraries(stochastic_newmark_engine PUBLIC control_engine)
# The block passes of the step, the covariance update and the sampler's kernels have one copy per instruction-set
# level (drillsim/isa_copies.inc), and AVX-512F brings FMA: without contraction every copy gives the same bits
# (tests/at/test_sampler_isa_levels.cpp fails if sampler_kernels.cpp is built with contraction).
drillsim_isa_copies(newmark_step.cpp stochastic_newmark.cpp sampler_kernels.cpp)
set_source_files_properties(newmark_sampler.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
