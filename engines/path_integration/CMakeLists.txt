# 2-D (x, x') path integration of any system with a Gaussian short-time transition (path_integration, [pi]), and
# its 1-D siblings (first_order: stationary; first_order_transient: transient with a stick point).
drillsim_add_model_code(path_integration_engine SOURCES grid.cpp transition.cpp path_integrator.cpp reflected_kernel.cpp first_order.cpp
                        scalar_transition.cpp first_order_transient.cpp kernel_resolution.cpp release_window.cpp
                        stuck_start.cpp balance_table.cpp)
target_include_directories(path_integration_engine PUBLIC "${PROJECT_SOURCE_DIR}")
