# drillsim_add_plugin(<target> SOURCES <files...> [LIBRARIES <libs...>] [OUTPUT_DIRECTORY <dir>])
#
# Builds one plugin as a MODULE library <target>.drillsim.so with hidden visibility (only the three
# BOOST_DLL_ALIAS symbols are exported). The host opens only files named *.drillsim.so in a plugin folder, so
# any other library there is left alone. Inside the drillsim tree the library lands in the built-in plugin
# folder and is installed with the host; a third-party project gets the same function from
# find_package(drillsim).
function(drillsim_add_plugin target)
  cmake_parse_arguments(PLUGIN "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${PLUGIN_SOURCES})
  set_target_properties(${target} PROPERTIES PREFIX "" SUFFIX ".drillsim.so" CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${target} PRIVATE drillsim::sdk drillsim::numerics ${PLUGIN_LIBRARIES})
  if(TARGET drillsim_warnings)
    target_link_libraries(${target} PRIVATE drillsim_warnings)
  endif()
  # Inside the drillsim tree (DRILLSIM_PCH): the SDK's precompiled header, shared by every plugin and engine.
  if(TARGET drillsim_model_pch)
    target_precompile_headers(${target} REUSE_FROM drillsim_model_pch)
  endif()
  if(PLUGIN_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${PLUGIN_OUTPUT_DIRECTORY}")
  elseif(DEFINED DRILLSIM_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${DRILLSIM_PLUGIN_OUTPUT_DIR}"
                                               INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION "${DRILLSIM_PLUGIN_DIR}")
    set_property(GLOBAL APPEND PROPERTY DRILLSIM_BUILTIN_PLUGINS ${target})
  endif()
endfunction()

# drillsim_add_model_code(<target> SOURCES <files...>)
#
# Model or solver code (no export macro) that more than one target needs: a plugin, another plugin, the test
# binary, a benchmark. It is compiled once as an OBJECT library, and each target that links it gets the objects.
function(drillsim_add_model_code target)
  cmake_parse_arguments(MODEL "" "" "SOURCES" ${ARGN})
  add_library(${target} OBJECT ${MODEL_SOURCES})
  target_link_libraries(${target} PUBLIC drillsim::sdk drillsim::numerics)
  if(TARGET drillsim_warnings)
    target_link_libraries(${target} PRIVATE drillsim_warnings)
  endif()
  if(TARGET drillsim_model_pch)
    target_precompile_headers(${target} REUSE_FROM drillsim_model_pch)
  endif()
endfunction()

# drillsim_isa_copies(<sources...>)
#
# Sources that compile a kernel file once per instruction-set level through <drillsim/isa_copies.inc>: compiled
# without contraction into fused multiply-adds (AVX-512F has them, the baseline has not, so every level gives the
# same bits), with the source's folder on the quoted include path, where isa_copies.inc finds the kernel file.
# Call it in the folder whose CMakeLists.txt adds the sources to their target.
function(drillsim_isa_copies)
  foreach(source IN LISTS ARGN)
    get_filename_component(path "${source}" ABSOLUTE)
    get_filename_component(folder "${path}" DIRECTORY)
    set_property(SOURCE "${source}" APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off "-iquote${folder}")
  endforeach()
endfunction()
