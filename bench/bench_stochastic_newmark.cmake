# Model and solver code of the chapter-5 solvers linked into bench_stochastic_newmark.
set(BENCH_EXTRA_LIBRARIES axial_torsional_model drag_bit_model stochastic_newmark_engine axial_torsional_sampler)
