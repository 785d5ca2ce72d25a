# Model code of the torsional FEM Monte Carlo linked into bench_torsional_fem.
set(BENCH_EXTRA_LIBRARIES torsional_fem_engine)
