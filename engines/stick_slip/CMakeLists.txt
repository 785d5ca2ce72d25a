# Single-DOF stick-slip model, its block-batched Monte Carlo and the deterministic reference cycle
# (stick_slip_monte_carlo, path_integration, the [sdof] tests, bench_sdof).
drillsim_add_model_code(stick_slip_engine SOURCES sdof_system.cpp block_simulation.cpp reference_cycle.cpp
                        reference_cycle_report.cpp step_kernels.cpp)
target_include_directories(stick_slip_engine PUBLIC "${PROJECT_SOURCE_DIR}")
# One copy of the step kernel per instruction set (drillsim/isa_copies.inc), without contraction into FMA.
drillsim_isa_copies(step_kernels.cpp)
