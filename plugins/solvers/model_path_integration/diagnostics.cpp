#include "diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "engines/path_integration/balance_table.hpp"

namespace drillsim::model_pi {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;
}

void write_chapter_diagnostics(ResultSink& sink, const model_mc::MarchDiagnostics& d, double omega_n,
                               bool reflection_drift) {
  namespace pi = path_integration;
  const bool chapter = omega_n > 0.0;
  // The chapter's change of variables (eq 4.15) or none.
  const double x_scale = chapter ? 1.0 / two_pi : 1.0, v_scale = chapter ? 1.0 / (two_pi * omega_n) : 1.0;
  const double t_scale = chapter ? omega_n : 1.0;
  const double G = d.noise_intensity * v_scale * v_scale / t_scale;  // E[dW^2] = G dt in the scaled rate and time
  sink.scalar("pi.noise_intensity", G);
  sink.scalar("pi.S0", G / two_pi);
  sink.scalar("pi.reflection_pause", reflection_drift ? 1.0 : 0.0);
  if (std::isfinite(d.pause_at_leave)) sink.scalar("pi.reflection_pause_kappa_at_leave", d.pause_at_leave);
  if (d.window) {
    sink.scalar("pi.release_window_x_min", d.window_grid.x_min * x_scale);
    sink.scalar("pi.release_window_x_max", d.window_grid.x_max * x_scale);
    sink.scalar("pi.release_window_v_min", d.window_grid.v_min * v_scale);
  }
  Table balance = pi::balance_table(chapter ? "1" : "s");
  double worst_step = 0.0, worst_total = 0.0, worst_outflow = 0.0;
  double resolution_x = std::numeric_limits<double>::infinity(), resolution_v = resolution_x;
  bool all_linear = true;
  for (std::size_t k = 0; k < d.steps.size(); ++k) {
    const pi::StepReport& r = d.steps[k];
    pi::add_balance_row(balance, k + 1, r.time * t_scale, r, d.step_outflow[k]);
    worst_step = std::max(worst_step, r.step_error);
    worst_total = std::max(worst_total, std::abs(r.total - 1.0));
    worst_outflow = std::max(worst_outflow, d.step_outflow[k]);
    all_linear = all_linear && r.linear;
    // As the chapter: the exact linear kernel's resolution, over the steps with more than one source.
    if (r.linear && r.sources > 1) {
      resolution_x = std::min(resolution_x, r.sigma_x_per_node);
      resolution_v = std::min(resolution_v, r.sigma_v_per_node);
    }
  }
  sink.scalar("pi.steps", static_cast<double>(d.steps.size()));
  sink.scalar("pi.linear", all_linear && !d.steps.empty() ? 1.0 : 0.0);
  sink.scalar("pi.max_step_error", worst_step);
  sink.scalar("pi.max_total_error", worst_total);
  sink.scalar("pi.max_step_outflow", worst_outflow);
  if (!d.steps.empty()) {
    const pi::StepReport& last = d.steps.back();
    sink.scalar("pi.outside_total", last.outflow);
    sink.scalar("pi.unresolved", last.unresolved);
    for (std::size_t side = 0; side < pi::bound_count; ++side)
      sink.scalar(std::string("pi.outflow_") + pi::bound_names[side], last.outflow_by_bound[side]);
  }
  if (std::isfinite(resolution_x)) {
    sink.scalar("pi.sigma_x_per_node", resolution_x);
    sink.scalar("pi.sigma_v_per_node", resolution_v);
  }
  sink.table(std::move(balance));
}

}  // namespace drillsim::model_pi
