// model_path_integration's step-by-step diagnostics under the chapter-4 path_integration's names and meaning
// (docs/path-integration.md 4, 9): pi.S0, pi.noise_intensity, pi.linear, pi.steps, pi.unresolved, pi.max_step_error,
// pi.max_step_outflow, pi.max_total_error, pi.outflow_<bound>, pi.outside_total, pi.reflection_pause,
// pi.reflection_pause_kappa_at_leave, pi.release_window_{x_min, x_max, v_min}, pi.sigma_{x,v}_per_node and the table
// pi/balance. With the chapter's phase maps in its dimensionless units (x = q / 2 pi, x' = q' / (2 pi omega_n),
// t = omega_n t_s, so G~ = G / ((2 pi omega_n)^2 omega_n)); otherwise in the model's SI units (t in s).
#pragma once

#include <drillsim/sdk.hpp>

#include "engines/model/model_path_integration.hpp"

namespace drillsim::model_pi {

/// omega_n > 0: the chapter's units; NaN: SI. `reflection_drift`: whether the march reflected with the pause.
void write_chapter_diagnostics(ResultSink& sink, const model_mc::MarchDiagnostics& diagnostics, double omega_n,
                               bool reflection_drift);

}  // namespace drillsim::model_pi
