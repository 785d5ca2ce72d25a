# Soft-string kernel and well library linked into bench_torque_drag.
set(BENCH_EXTRA_LIBRARIES soft_string_model torque_drag_well)
