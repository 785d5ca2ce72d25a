# Single-DOF stick-slip core linked into bench_sdof (the plugins it loads are built-ins).
set(BENCH_EXTRA_LIBRARIES stick_slip_engine)
