# The path-integration engine, linked in directly (pure numerics, no plugin boundary).
set(BENCH_EXTRA_LIBRARIES path_integration_engine)
