# The writer tests read results.h5 back with the HDF5 C++ API. The test target does not exist yet when
# this file is included, so the link is deferred to the end of the tests folder.
# HL: the dimension-scale checks (H5DSis_attached) use libhdf5's high-level library.
find_package(HDF5 REQUIRED COMPONENTS CXX HL)
cmake_language(DEFER CALL target_link_libraries drillsim_tests PRIVATE ${HDF5_HL_LIBRARIES} ${HDF5_CXX_LIBRARIES})
cmake_language(DEFER CALL target_include_directories drillsim_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})

# The Plot -> gnuplot script translation is tested directly, without gnuplot installed.
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES gnuplot_script)

# The field-units test reads surveys with the well engine's reader (engines/well/survey.hpp).
list(APPEND DRILLSIM_TEST_EXTRA_LIBRARIES torque_drag_well)
