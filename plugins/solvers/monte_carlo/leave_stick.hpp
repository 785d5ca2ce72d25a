// monte_carlo's initial_state = "leave_stick" and its marked instants (docs/stick-slip.md, section 4.6; Fig 4.4):
// every sample starts on the stick line at t0 and leaves stick at the common instant t1, each at the twist where the
// torque the stuck contact must hold reaches its own static capacity s_i = W r_b mu1_i (eq 4.23, the per-sample mu1
// when [static_friction] draws it). t1 and the marked spacing Delta = T_slip / 12 (t1 the leave, t13 = t1 + T_slip the
// deterministic entry) come from the deterministic stick-slip cycle of the same model, stepped by the same stepper
// and step from rest over the model contract (not the chapter solver's own cycle search, which knows only
// sdof_torsional): the same numerics as the samples, so its located transitions (contact_events.hpp) are theirs too.
//
// In stick the contact DOF moves with the ground, q(t) = q(t0) + Omega (t - t0), and the torque it must hold is
// r(q, t) = M_cc q'' with no friction and no noise (contact_events.hpp). For a one-DOF linear model r is affine in q,
// r = r0 + slope q, constant in t in stick (eq 4.7: the cutting torque is a there), and r moves at slope Omega: sample
// i leaves when r reaches target_i = s_i sgn(slope Omega), at q_i = (target_i - r0) / slope (eq 4.23).
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <string>
#include <vector>

#include "engines/model/contact_events.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/reference_cycle_keys.hpp"

namespace drillsim::model_mc {

constexpr std::size_t leave_stick_marks = 14;           // t0..t13 (seed section 4.6)
constexpr std::size_t leave_stick_slip_intervals = 12;  // t1 = leave, t13 = entry

struct LeaveStickPlan {
  std::size_t dof = 0;                  // the contact DOF (the model's only free DOF)
  double ground_speed = 0.0;            // Omega, rad/s (or m/s)
  double holding_at_zero = 0.0;         // r0 = r(q = 0) in stick, N m
  double holding_slope = 0.0;           // d r / d q in stick, N m / rad
  double leave_sign = 0.0;              // sgn(slope Omega): r reaches +s (1) or -s (-1) as the stick phase goes on
  double leave_time = 0.0;              // t1 of the deterministic cycle, s (model time)
  double t_start = 0.0;                 // t0 = t1 - Delta, s
  double delta = 0.0;                   // Delta = T_slip / 12, s
  double period = 0.0;                  // the deterministic stick-slip period, leave to leave, s
  double slip_duration = 0.0;           // leave to the next entry, s
  double previous_period = 0.0;         // the cycle before (periodicity check), s
  std::vector<double> mark_times = {};  // t0..t13, s from t0
};

/// Refusal text (empty: it applies) for a leave_stick start of this system: exactly one friction or bit-rock contact,
/// on the model's only free DOF, no nonlinear force, a second-order model.
[[nodiscard]] std::string leave_stick_refusal(const ModelSystem& system);

/// The deterministic cycle from rest over `search_duration` s (no noise, the law's own coefficients) and the plan;
/// an invalid Status naming what is missing (no stick-slip cycle, a stick phase that never ends).
Status plan_leave_stick(const ModelSystem& system, const StickRule& rule, const StochasticStepper& stepper, double dt,
                        double search_duration, LeaveStickPlan& plan);

/// plan_leave_stick once per solver object: its validate() searches, and its run() -- the host runs the object it
/// validated (host/src/study_check.hpp) -- takes the kept plan when the inputs are those it was searched for (the
/// fingerprint below), so the search of leave_stick_search_duration / dt steps runs once per case. A run over other
/// inputs, or of an object never validated, searches again. The object's own state, never shared between objects.
class LeaveStickSearch {
 public:
  Status plan(const ModelSystem& system, const StickRule& rule, const StochasticStepper& stepper, double dt,
              double search_duration, LeaveStickPlan& plan);
  /// Whether the last plan() took the kept plan instead of searching (summary.json leave_stick.run_searches is 0
  /// then: the run used the cycle validate() found).
  [[nodiscard]] bool reused() const noexcept { return reused_; }

 private:
  std::vector<double> key_ = {};  // the fingerprint of the kept plan's inputs (empty: none kept)
  LeaveStickPlan kept_ = {};
  bool reused_ = false;
};

/// Sample i's coordinate at t0: on the stick line, Omega (Delta + 1e-6 dt) before its leave twist for capacity
/// `capacity` (the 1e-6 dt keeps every sample just stuck at the node t1 instead of rounding deciding, as the chapter
/// solver does).
[[nodiscard]] double leave_stick_start(const LeaveStickPlan& plan, double capacity, double dt) noexcept;

/// The chapter-4 deterministic cycle of the same model (engines/model/reference_cycle_keys.hpp: the chapter solvers'
/// own search, at this run's step dt in s, mu1 the mean of `static_input` or the law's own) whose keys and tables the
/// run writes beside its own leave_stick.* ones. Empty `why`: found; otherwise why not (the model is not the
/// chapter's one-DOF torsional model with a bit-rock law, or the search refused the step).
void plan_chapter_cycle(const ModelSystem& system, const RandomInput* static_input, double dt,
                        sdof::ChapterCycle& chapter, std::string& why);

}  // namespace drillsim::model_mc
