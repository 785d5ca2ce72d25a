#Any ElementModel under the model contract as ODEs stepped by stochastic schemes, and the exact stationary
#references(Fokker - Planck, Lyapunov) : monte_carlo, linear_covariance, the[models] tests.
drillsim_add_model_code(model_engine SOURCES model_system.cpp stationary_reference.cpp contact_events.cpp)
    target_include_directories(model_engine PUBLIC "${PROJECT_SOURCE_DIR}")
