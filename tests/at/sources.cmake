# Pure chapter-5 model and solver code the [at] tests call directly (compiled once, in the plugins' folders).
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES axial_torsional_model drag_bit_model stochastic_newmark_engine
     axial_torsional_sampler)
