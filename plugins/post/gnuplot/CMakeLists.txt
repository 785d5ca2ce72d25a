drillsim_add_plugin(gnuplot SOURCES gnuplot.cpp gnuplot_script.cpp)
