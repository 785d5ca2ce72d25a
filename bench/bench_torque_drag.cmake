# Soft-string kernel and well library compiled into bench_torque_drag.
list(APPEND BENCH_EXTRA_SOURCES ${PROJECT_SOURCE_DIR}/plugins/drag/soft_string/soft_string_kernel.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/trajectory.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/section_builder.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/drillstring.cpp
     ${PROJECT_SOURCE_DIR}/plugins/solvers/torque_drag/well/discretisation.cpp)
