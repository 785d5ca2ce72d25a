# The path-integration engine, compiled in directly (pure numerics, no plugin boundary).
set(BENCH_EXTRA_SOURCES ${PROJECT_SOURCE_DIR}/plugins/solvers/path_integration/engine/grid.cpp
                        ${PROJECT_SOURCE_DIR}/plugins/solvers/path_integration/engine/transition.cpp
                        ${PROJECT_SOURCE_DIR}/plugins/solvers/path_integration/engine/path_integrator.cpp)
