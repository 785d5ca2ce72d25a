#include "monte_carlo_study.hpp"

#include <chrono>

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
  const NewmarkSampler sampler(study.system, *study.step, study.initial, settings);
  out.samples = static_cast<std::size_t>(samples);
  DRILLSIM_TRY(context.map_samples(
      samples, sampler.values_per_sample(),
      [&](std::uint64_t first, std::size_t count, double* values) { return sampler.run(first, count, values); },
      out.values));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::ok();
}

}  // namespace drillsim::at
