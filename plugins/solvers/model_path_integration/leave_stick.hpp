// model_path_integration's initial_state = "leave_stick" (seed section 4.6, Fig 4.4; docs/path-integration.md 9):
// the start, the step and the marked instants of the chapter-4 path_integration taken from the chapter solvers' own
// deterministic cycle search (engines/model/reference_cycle_keys.hpp) instead of numbers copied from a chapter run.
// From the cycle's leave instant t1, its slip duration T_slip and the leave point x0 = f1 - c omega~ (eq 4.23), all
// dimensionless (t = omega_n t_s, x = q / 2 pi):
//   delta = T_slip / 12 (t1 the leave, t13 = t1 + T_slip the deterministic entry),
//   tau = delta / (n omega_n) s, n = marked_substeps (the chapter's substeps),
//   start_time = (t1 - delta) / omega_n s (the harmonic's phase at t0),
//   the start stuck at q = 2 pi (x0 - omega~ delta) rad at the ground speed (the top speed, rad/s),
//   output instants t1..t13: steps k n, k = 1..13 (point_00 is the start t0).
// The run writes the chapter Monte Carlo's deterministic.* and top-level keys (write_chapter_cycle_keys) and the
// chapter PI's pi.leave_time, pi.leave_x, pi.marked_interval, pi.slip_duration (dimensionless, as there).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <vector>

#include "engines/model/model_path_integration.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/reference_cycle_keys.hpp"

namespace drillsim::model_pi {

struct LeaveStickStart {
  sdof::ChapterCycle chapter = {};
  double tau = 0.0;                       // s
  model_mc::TransientStart start = {};    // SI: rad, rad/s, s
  std::vector<std::uint64_t> steps = {};  // the output steps of t1..t13
  double leave_x = 0.0;                   // x0, dimensionless
};

/// The cycle search at `dt` (s, the chapter's time_step) and the start it gives; an invalid Status naming why the
/// model cannot be served (not a one-DOF torsional model with a bit-rock law and a friction law, no stick-slip
/// cycle, the step at or above 2 / omega_n).
Status plan_leave_stick_start(const model_mc::ModelSystem& system, double dt, std::size_t marked_substeps,
                              LeaveStickStart& out);

/// The chapter keys (write_chapter_cycle_keys) and the chapter PI's pi.leave_time, pi.leave_x, pi.marked_interval,
/// pi.slip_duration.
void write_leave_stick_keys(const LeaveStickStart& start, const ElementModel& model, ResultSink& sink);

}  // namespace drillsim::model_pi
