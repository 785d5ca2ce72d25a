drillsim_add_plugin(bernoulli SOURCES bernoulli.cpp)
