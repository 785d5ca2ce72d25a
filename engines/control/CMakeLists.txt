# The top-drive speed loop the controller plugins (plugins/control/) share; header-only.
add_library(control_engine INTERFACE)
target_include_directories(control_engine INTERFACE "${PROJECT_SOURCE_DIR}")
