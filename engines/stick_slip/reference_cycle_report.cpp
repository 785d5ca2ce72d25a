#include "reference_cycle_report.hpp"

#include <cmath>
#include <cstdint>
#include <drillsim/stick_slip.hpp>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "block_simulation.hpp"

namespace drillsim::sdof {

namespace {

std::string indexed(const std::string& stem, std::size_t k) { return stem + (k < 10 ? "_0" : "_") + std::to_string(k); }

}  // namespace

void write_reference_cycle(const SdofSystem& system, const ReferenceCycle& cycle, const CycleMarks& marks,
                           ResultSink& results) {
  const double ts = system.time_scale;
  results.scalar("deterministic.has_stick", cycle.has_stick ? 1.0 : 0.0);
  results.scalar("deterministic.multiplicity", cycle.multiplicity);
  results.scalar("deterministic.simulated_periods", static_cast<double>(cycle.simulated_periods));
  // R (eq 4.40) of the settled motion over whole cycles; for a period-p orbit this averages its p cycles.
  results.scalar("deterministic.stick_ratio", cycle.long_run_stick_ratio);
  if (cycle.has_stick) {
    results.scalar("deterministic.period", cycle.period);
    results.scalar("deterministic.period_s", cycle.period * ts);
    results.scalar("deterministic.slip_duration", cycle.slip_duration);
    results.scalar("deterministic.slip_duration_s", cycle.slip_duration * ts);
    results.scalar("deterministic.stick_duration", cycle.stick_duration);
    results.scalar("deterministic.stick_duration_s", cycle.stick_duration * ts);
    results.scalar("deterministic.leave_x", cycle.leave_x);
    results.scalar("deterministic.entry_x", cycle.entry_x);
    results.scalar("deterministic.leave_phase_rad", cycle.leave_phase);
    results.scalar("deterministic.cycle_stick_ratio", cycle.stick_ratio);  // of the last cycle alone
    results.scalar("deterministic.marked_interval", marks.delta);
  }
  // Bifurcation data (Figs 4.14-4.16): a fixed count of points, repeating a short orbit, so a sweep puts them in
  // columns of sweep.csv.
  const std::size_t points = marks.bifurcation_points;
  Table bifurcation{"deterministic/bifurcation",
                    "x at the last stick entries and at the last forcing periods (stroboscopic)",
                    {{"k", "1", {}}, {"strobe_x", "1", {}}, {"strobe_v", "1", {}}, {"entry_x", "1", {}}}};
  for (std::size_t k = 0; k < points && !cycle.strobe_x.empty(); ++k) {
    const std::size_t s = k % cycle.strobe_x.size();
    results.scalar(indexed("deterministic.strobe_x", k), cycle.strobe_x[s]);
    bifurcation.columns[0].values.push_back(static_cast<double>(k));
    bifurcation.columns[1].values.push_back(cycle.strobe_x[s]);
    bifurcation.columns[2].values.push_back(cycle.strobe_v[s]);
    const double entry = cycle.entry_positions.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                       : cycle.entry_positions[k % cycle.entry_positions.size()];
    if (std::isfinite(entry)) results.scalar(indexed("deterministic.entry_x", k), entry);
    bifurcation.columns[3].values.push_back(entry);
  }
  if (!bifurcation.columns[0].values.empty()) results.table(std::move(bifurcation));
  if (!cycle.has_stick) return;

  // Phase plane of one period (Fig 4.6), traced at the marked step as the chapter Monte Carlo traces it.
  const Trace trace = trace_cycle(system, cycle, marks.marked_dt, 2000);
  Table path{"deterministic/cycle",
             "deterministic stick-slip cycle from its leave point (Fig 4.6)",
             {{"t", "1", trace.time},
              {"t_s", "s", {}},
              {"x", "1", trace.x},
              {"v", "1", trace.v},
              {"sticking", "1", trace.sticking}}};
  for (double t : trace.time) path.columns[1].values.push_back(t * ts);
  {
    // Stick-slip severity of the cycle: the bit's speed over the rock is u = omega~ - v (0 in stick), scale-free; the
    // trace runs a little past one period and is cut at leave + period (the last point interpolated).
    std::vector<double> time, speed;
    std::vector<std::uint8_t> stuck;
    const double cycle_end = trace.time.empty() ? 0.0 : trace.time.front() + cycle.period;
    for (std::size_t k = 0; k < trace.v.size(); ++k) {
      double t = trace.time[k], v = trace.v[k];
      if (t > cycle_end && k > 0) {
        const double f = (cycle_end - trace.time[k - 1]) / (t - trace.time[k - 1]);
        t = cycle_end;
        v = stick_slip::lerp(trace.v[k - 1], v, f);
      }
      time.push_back(t);
      speed.push_back(system.stick_speed - v);
      stuck.push_back(trace.sticking[k] != 0.0 ? 1 : 0);
      if (t >= cycle_end) break;
    }
    const double severity = stick_slip::severity_index(time.data(), speed.data(), stuck.data(), speed.size()).index;
    if (std::isfinite(severity)) results.scalar("deterministic.stick_slip_severity_1", severity);
  }
  results.table(std::move(path));
  // The marked instants t0..t13 on the deterministic cycle, from t0 = t1 - delta stuck omega~ (delta + 1e-6 dt)
  // before the leave point, as the chapter Monte Carlo's samples start.
  const double t_start = cycle.leave_time - marks.delta;
  BlockSimulation walk(system, NoiseSource{}, 0, 1, nullptr, marks.marked_dt, t_start, 8);
  walk.start_in_stick(0,
                      system.leave_position(system.f_s) - system.stick_speed * (marks.delta + 1e-6 * marks.marked_dt));
  Table points_table{
      "deterministic/marked_points",
      "the marked instants t0..t13 (Fig 4.6)",
      {{"point", "1", {}}, {"t", "1", {}}, {"t_s", "s", {}}, {"x", "1", {}}, {"v", "1", {}}, {"sticking", "1", {}}}};
  if (!walk.initialise()) return;
  for (std::size_t k = 0; k < marks.marked_points; ++k) {
    if (!walk.advance(k * marks.steps_per_interval - walk.step())) return;
    const double values[] = {static_cast<double>(k),      walk.time(), walk.time() * ts, walk.x(0), walk.v(0),
                             walk.sticking(0) ? 1.0 : 0.0};
    for (std::size_t c = 0; c < 6; ++c) points_table.columns[c].values.push_back(values[c]);
  }
  results.table(std::move(points_table));
}

}  // namespace drillsim::sdof
