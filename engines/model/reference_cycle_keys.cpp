#include "reference_cycle_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/stick_slip.hpp>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engines/stick_slip/reference_cycle_report.hpp"

namespace drillsim::sdof {

namespace {

using law_checks::number;

}  // namespace

std::string chapter_cycle_refusal(const ElementModel* model, const BitRockLaw* bit, const FrictionLaw* friction,
                                  double nominal_static_coefficient) {
  if (model == nullptr || bit == nullptr || friction == nullptr)
    return "the chapter-4 deterministic cycle needs a [model], a [bit_rock] law and a [friction] law";
  try {
    const SdofSystem system(*model, *bit, *friction, nominal_static_coefficient);
    (void)system;
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

Status find_chapter_cycle(const ElementModel& model, const BitRockLaw& bit, const FrictionLaw& friction,
                          double nominal_static_coefficient, const ChapterCycleSettings& settings, ChapterCycle& out) {
  out = ChapterCycle{};
  try {
    auto system = std::make_shared<const SdofSystem>(model, bit, friction, nominal_static_coefficient);
    out.settings = settings;
    out.dt = settings.time_step_s * system->natural_frequency;
    // The chapter solvers' rules on their time_step (stick_slip_monte_carlo, path_integration).
    if (!(out.dt < 2.0))
      return Status::invalid("the chapter-4 deterministic cycle's step " + number(settings.time_step_s) +
                             " s is at or above the central-difference stability limit 2 / omega_n = " +
                             number(2.0 / system->natural_frequency) + " s");
    CycleSearch search;
    search.dt = out.dt;
    search.max_periods = settings.settle_periods;
    search.bifurcation_points = settings.bifurcation_points;
    const double search_steps = static_cast<double>(search.max_periods) * system->forcing_period() / out.dt;
    if (!(search_steps <= 1e9))
      return Status::invalid("the chapter-4 deterministic cycle search needs up to " + number(search_steps) +
                             " steps of " + number(settings.time_step_s) + " s (rule: at most 1e9)");
    out.cycle = find_reference_cycle(*system, search);
    // The chapter Monte Carlo's plan (its make_plan): the step shortened to divide the marked spacing.
    out.marked_dt = out.dt;
    if (out.cycle.has_stick) {
      out.delta = out.cycle.slip_duration / static_cast<double>(chapter_slip_intervals);
      out.steps_per_interval = static_cast<std::size_t>(std::ceil(out.delta / out.dt - 1e-9));
      out.marked_dt = out.delta / static_cast<double>(out.steps_per_interval);
    }
    out.system = std::move(system);
  } catch (const std::invalid_argument& error) {
    return Status::invalid(error.what());
  } catch (const std::exception& error) {
    return Status::failure(error.what());
  }
  return Status::ok();
}

void write_chapter_cycle_keys(const ChapterCycle& chapter, const ElementModel& model, bool with_steps,
                              ResultSink& results) {
  const SdofSystem& system = *chapter.system;
  const double ts = system.time_scale;
  for (const auto& [name, value] : model.derived_quantities()) results.scalar(name, value);
  for (const auto& [name, value] : system.summary()) results.scalar(name, value);
  if (with_steps) {
    results.scalar("time_step_requested_s", chapter.settings.time_step_s);
    results.scalar("time_step", chapter.marked_dt);
    results.scalar("time_step_s", chapter.marked_dt * ts);
  }

  CycleMarks marks;
  marks.marked_dt = chapter.marked_dt;
  marks.delta = chapter.delta;
  marks.steps_per_interval = chapter.steps_per_interval;
  marks.marked_points = chapter_marked_points;
  marks.bifurcation_points = chapter.settings.bifurcation_points;
  write_reference_cycle(system, chapter.cycle, marks, results);
}

}  // namespace drillsim::sdof
