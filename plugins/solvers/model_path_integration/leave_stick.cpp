#include "leave_stick.hpp"

#include <cmath>
#include <string>

namespace drillsim::model_pi {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;
}

Status plan_leave_stick_start(const model_mc::ModelSystem& s, double dt, std::size_t marked_substeps,
                              LeaveStickStart& out) {
  out = LeaveStickStart{};
  // mu1: the friction law's own (the chapter PI's nominal mu1 without a random static coefficient).
  const double mu1 = std::nan("");
  const std::string why = sdof::chapter_cycle_refusal(s.model, s.bit_rock, s.friction, mu1);
  if (!why.empty()) return Status::invalid("initial_state = \"leave_stick\": " + why);
  sdof::ChapterCycleSettings settings;
  settings.time_step_s = dt;
  DRILLSIM_TRY(sdof::find_chapter_cycle(*s.model, *s.bit_rock, *s.friction, mu1, settings, out.chapter));
  const sdof::SdofSystem& system = *out.chapter.system;
  const sdof::ReferenceCycle& cycle = out.chapter.cycle;
  if (!cycle.has_stick)
    return Status::invalid(
        "initial_state = \"leave_stick\": the deterministic motion has no stick-slip cycle (no "
        "stick in the settled window after " +
        std::to_string(cycle.simulated_periods) + " forcing periods), so there is no leave to start from");
  const double delta = out.chapter.delta, omega_n = system.natural_frequency;
  out.leave_x = system.leave_position(system.f_s);  // eq 4.23
  out.tau = delta / (static_cast<double>(marked_substeps) * omega_n);
  out.start.time = (cycle.leave_time - delta) / omega_n;
  out.start.mean_x = two_pi * (out.leave_x - system.stick_speed * delta);
  out.start.mean_v = system.top_speed;  // the stick line: the bit turns with the top
  for (std::size_t k = 1; k < sdof::chapter_marked_points; ++k)
    out.steps.push_back(static_cast<std::uint64_t>(k * marked_substeps));
  return Status::ok();
}

void write_leave_stick_keys(const LeaveStickStart& start, const ElementModel& model, ResultSink& sink) {
  sdof::write_chapter_cycle_keys(start.chapter, model, false, sink);
  sink.scalar("pi.leave_time", start.chapter.cycle.leave_time);
  sink.scalar("pi.slip_duration", start.chapter.cycle.slip_duration);
  sink.scalar("pi.marked_interval", start.chapter.delta);
  sink.scalar("pi.leave_x", start.leave_x);
}

}  // namespace drillsim::model_pi
