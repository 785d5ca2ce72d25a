#Any ElementModel under the model contract as ODEs stepped by stochastic schemes, and the exact stationary
#references(Fokker - Planck, Lyapunov) : monte_carlo, linear_covariance, the[models] tests.
drillsim_add_model_code(model_engine SOURCES model_system.cpp model_setup.cpp stationary_reference.cpp structural_stepping.cpp
                        contact_events.cpp event_statistics.cpp gaussian_closure.cpp closed_loop_linearisation.cpp)
    target_include_directories(model_engine PUBLIC "${PROJECT_SOURCE_DIR}")
# Path integration of a one-DOF contract model (stationary_path_integration, the [models] tests); link it with
# model_engine and path_integration_engine (object libraries: each final target links all three).
drillsim_add_model_code(model_path_integration_engine SOURCES model_path_integration.cpp)
target_include_directories(model_path_integration_engine PUBLIC "${PROJECT_SOURCE_DIR}")
# The chapter-4 deterministic reference cycle and its summary keys for the general solvers (monte_carlo and
# model_path_integration with initial_state = "leave_stick"); link it with stick_slip_engine.
drillsim_add_model_code(reference_cycle_keys_engine SOURCES reference_cycle_keys.cpp)
target_include_directories(reference_cycle_keys_engine PUBLIC "${PROJECT_SOURCE_DIR}")
