# HL: the dimension scales (H5DSset_scale, H5DSattach_scale) are in libhdf5's high-level library.
find_package(HDF5 REQUIRED COMPONENTS CXX HL)
drillsim_add_plugin(hdf5 SOURCES hdf5.cpp LIBRARIES ${HDF5_HL_LIBRARIES} ${HDF5_CXX_LIBRARIES})
target_include_directories(hdf5 SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(hdf5 PRIVATE ${HDF5_DEFINITIONS} ${HDF5_CXX_DEFINITIONS})
