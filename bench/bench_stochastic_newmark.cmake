# Model and solver code of the chapter-5 solvers compiled into bench_stochastic_newmark (no export macro in these).
list(APPEND BENCH_EXTRA_SOURCES
     ${PROJECT_SOURCE_DIR}/plugins/elements/axial_torsional_bar/axial_torsional_string.cpp
     ${PROJECT_SOURCE_DIR}/plugins/bit_rock/drag_bit/drag_bit_law.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/statistical_linearisation/engine/newmark_step.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/statistical_linearisation/engine/stochastic_newmark.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/statistical_linearisation/engine/bit_system.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/statistical_linearisation/engine/bit_linearisation.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/statistical_linearisation/engine/study.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/axial_torsional_monte_carlo/engine/newmark_sampler.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/axial_torsional_monte_carlo/engine/monte_carlo_study.cpp)
