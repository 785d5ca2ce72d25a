#include "monte_carlo_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <drillsim/statistics.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "newmark_sampler.hpp"

namespace drillsim::at {

Status run_monte_carlo(StudyContext& context, const Study& study, std::uint64_t samples, std::size_t block,
                       MonteCarloResult& out) {
  const auto start = std::chrono::steady_clock::now();
  SamplerSettings settings;
  settings.steps = study.grid.steps;
  settings.record_steps = study.grid.record_steps;
  settings.excitation = study.excitation;
  settings.noise_dof = study.noise_dof;
  settings.noise = study.noise;
  settings.seed = context.seed();
  settings.noise_stream = context.stream("excitation");
  settings.bridge_stream = context.stream("excitation.within_step");
  settings.block = block;
  settings.analysis_start_step = study.analysis_start_step;
  settings.controller = study.controller;
  settings.bit_speed_delay_steps = study.bit_speed_delay_steps;
  const NewmarkSampler sampler(study.system, *study.step, study.initial, settings);
  out.samples = static_cast<std::size_t>(samples);
  out.stride = sampler.values_per_sample();
  DRILLSIM_TRY(context.map_samples(
      samples, sampler.values_per_sample(),
      [&](std::uint64_t first, std::size_t count, double* values) { return sampler.run(first, count, values); },
      out.values));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::ok();
}

void publish_stick_and_drive(StudyContext& context, const Study& study, const MonteCarloResult& mc) {
  ResultSink& sink = context.results();
  const std::size_t n = mc.samples, summary = 2 * study.grid.record_steps.size();
  const auto window = static_cast<double>(study.grid.steps - study.analysis_start_step);
  std::vector<double> fraction(n), error(n);
  double sticking = 0.0, saturated = 0.0, ever_saturated = 0.0, torque_change = 0.0, momentum = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    const double* v = mc.values.data() + s * mc.stride + summary;
    fraction[s] = v[stuck_steps] / window;
    sticking += v[stuck_steps] > 0.0 ? 1.0 : 0.0;
    error[s] = v[top_speed_error_max];
    saturated += v[saturated_steps];
    ever_saturated += v[saturated_steps] > 0.0 ? 1.0 : 0.0;
    torque_change = std::max(torque_change, v[surface_torque_change]);
    momentum += v[angular_momentum_end] / static_cast<double>(n);
  }
  const stats::Moments f = stats::moments(fraction.data(), n);
  const double p = sticking / static_cast<double>(n);
  sink.scalar("mc_analysis_start_s", static_cast<double>(study.analysis_start_step) * study.grid.dt);
  sink.scalar("mc_stick_fraction_1", f.mean);
  sink.scalar("mc_stick_fraction_stderr_1", f.mean_stderr);
  sink.scalar("mc_stick_slip_probability_1", p);
  sink.scalar("mc_stick_slip_probability_stderr_1", std::sqrt(p * (1.0 - p) / static_cast<double>(n)));
  if (study.controller == nullptr) return;
  for (const auto& [name, value] : study.controller->gains()) sink.scalar("controller." + name, value);
  const double steps = saturated / (static_cast<double>(n) * static_cast<double>(study.grid.steps));
  sink.scalar("controller.steady_motor_torque_N_m", study.initial.drive_torque);
  sink.scalar("controller.saturated_step_fraction", steps);
  sink.scalar("controller.samples_saturated_fraction", ever_saturated / static_cast<double>(n));
  const stats::Moments e = stats::moments(error.data(), n);
  sink.scalar("controller.top_speed_error_max_rad_s", e.mean);
  sink.scalar("controller.top_speed_error_max_rad_s_stderr", e.mean_stderr);
  sink.scalar("controller.surface_torque_change_max_N_m", torque_change);
  sink.scalar("controller.angular_momentum_end_mean_N_m_s", momentum);
  if (saturated > 0.0) {
    std::ostringstream percent;
    percent.precision(3);
    percent << steps * 100.0;
    context.warn("the top drive was at its torque or power limit in " + percent.str() +
                 " % of the steps (controller.saturated_step_fraction): its response there is the drive's limit");
  }
}

}  // namespace drillsim::at
