find_package(HDF5 REQUIRED COMPONENTS CXX)
drillsim_add_plugin(hdf5 SOURCES hdf5.cpp LIBRARIES ${HDF5_CXX_LIBRARIES})
target_include_directories(hdf5 SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(hdf5 PRIVATE ${HDF5_DEFINITIONS} ${HDF5_CXX_DEFINITIONS})
