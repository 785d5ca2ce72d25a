# Engines: the numerical cores several solver plugins, the tests and the benchmarks share. Each folder is one
# engine; each engine is an OBJECT library (drillsim_add_model_code) that links the SDK and numerics. Users
# include them by their path from the source root, e.g. "engines/stick_slip/sdof_system.hpp". An engine never
# includes a plugin's folder.
file(GLOB engine_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS engine_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
