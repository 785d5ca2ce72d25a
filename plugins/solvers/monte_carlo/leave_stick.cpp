#include "leave_stick.hpp"

#include <cmath>
#include <cstdint>
#include <drillsim/stick_slip.hpp>
#include <string>
#include <vector>

namespace drillsim::model_mc {

std::string leave_stick_refusal(const ModelSystem& s) {
  if (s.first_order) return "a first-order model has no twist to start on the stick line";
  if (s.contacts.size() != 1)
    return "it needs exactly one friction or bit-rock contact (this model has " + std::to_string(s.contacts.size()) +
           ")";
  if (s.dofs != 1 || s.free_dofs.size() != 1 || s.free_dofs[0] != s.contacts[0].dof)
    return "it builds each sample's start on the stick line of a one-DOF model whose DOF carries the contact (this "
           "model has " +
           std::to_string(s.dofs) + " DOFs, " + std::to_string(s.free_dofs.size()) +
           " free): a string's stuck state below a moving top is not defined by the capacity alone";
  if (s.nonlinear) return "the model has a nonlinear force: the holding torque in stick is not affine in the twist";
  if (!s.controlled_dofs.empty()) return "the model's DOF is driven by a controller";
  return "";
}

namespace {

/// r = M_cc q'' of the stuck contact DOF at (q, t) with no friction (u = 0: sgn 0) and no noise.
Status holding_torque(const ModelSystem& s, std::size_t dof, double q, double time, double& r) {
  std::vector<double> qs(s.dofs, 0.0), vs(s.dofs, 0.0), a(s.dofs, 0.0);
  qs[dof] = q;
  vs[dof] = s.contacts[0].ground_speed;
  Workspace work;
  DRILLSIM_TRY(rates(s, 1, time, qs.data(), vs.data(), nullptr, a.data(), work));
  const auto i = static_cast<Eigen::Index>(dof);
  r = s.mass(i, i) * a[dof];
  return Status::ok();
}

}  // namespace

Status plan_leave_stick(const ModelSystem& s, const StickRule& rule, const StochasticStepper& stepper, double dt,
                        double search_duration, LeaveStickPlan& plan) {
  plan = LeaveStickPlan{};
  const ContactPoint& contact = s.contacts[0];
  plan.dof = contact.dof;
  plan.ground_speed = contact.ground_speed;

  // The deterministic motion from rest: one sample, no noise, the law's own coefficients.
  const std::size_t n = s.dofs;
  std::vector<double> q(n, 0.0), v(n, 0.0), xi(1, 0.0);
  start_at_rest(s, 1, q.data(), v.data());
  StickBlock block;
  start_stick(s, rule, 1, v.data(), 64, block);
  Workspace work;
  DriveTorque none;
  const auto steps = static_cast<std::uint64_t>(std::ceil(search_duration / dt - 1e-9));
  for (std::uint64_t k = 0; k < steps; ++k)
    DRILLSIM_TRY(step_with_stick(s, rule, stepper, 1, static_cast<double>(k) * dt, dt, q.data(), v.data(), xi.data(),
                                 none, block, work));
  // The last three complete cycles leave -> entry -> leave in the log: the last one is the plan's, the one before
  // tells whether the motion settled (a period-2 orbit or a drifting one is named, not averaged).
  const stick_slip::ContactBlock& log = block.contacts[0];
  const std::size_t logged = log.logged(0);
  const double* times = log.log_times(0);
  const std::int8_t* kinds = log.log_kinds(0);
  std::vector<double> leaves, entries;  // entries[j]: the first entry after leaves[j] (NaN: none)
  for (std::size_t j = 0; j < logged; ++j)
    if (kinds[j] == static_cast<std::int8_t>(stick_slip::Transition::leave_stick)) leaves.push_back(times[j]);
  if (leaves.size() < 3)
    return Status::invalid("initial_state = \"leave_stick\": the deterministic motion from rest left stick " +
                           std::to_string(leaves.size()) +
                           " times in leave_stick_search_duration = " + std::to_string(search_duration) +
                           " s (rule: at least 3, a stick-slip cycle to mark); lengthen the search or check the "
                           "model has stick-slip");
  const std::size_t last = leaves.size() - 2;  // the last complete cycle: leaves[last] -> leaves[last + 1]
  double entry = std::nan("");
  for (std::size_t j = 0; j < logged; ++j)
    if (kinds[j] == static_cast<std::int8_t>(stick_slip::Transition::enter_stick) && times[j] > leaves[last]) {
      entry = times[j];
      break;
    }
  if (!(entry < leaves[last + 1]))
    return Status::invalid("initial_state = \"leave_stick\": no entry into stick inside the deterministic cycle");
  plan.leave_time = leaves[last];
  plan.period = leaves[last + 1] - leaves[last];
  plan.previous_period = leaves[last] - leaves[last - 1];
  plan.slip_duration = entry - leaves[last];
  plan.delta = plan.slip_duration / static_cast<double>(leave_stick_slip_intervals);
  plan.t_start = plan.leave_time - plan.delta;
  // The holding torque in stick at t1, affine in the twist (leave_stick_refusal: a linear one-DOF model).
  double r1 = 0.0;
  DRILLSIM_TRY(holding_torque(s, plan.dof, 0.0, plan.leave_time, plan.holding_at_zero));
  DRILLSIM_TRY(holding_torque(s, plan.dof, 1.0, plan.leave_time, r1));
  plan.holding_slope = r1 - plan.holding_at_zero;
  const double rate = plan.holding_slope * plan.ground_speed;
  if (!(std::abs(rate) > 0.0) || !std::isfinite(rate))
    return Status::invalid(
        "initial_state = \"leave_stick\": the torque the stuck contact holds does not change in "
        "stick (ground speed " +
        std::to_string(plan.ground_speed) + ", stiffness " + std::to_string(-plan.holding_slope) +
        "): no sample would leave stick");
  plan.leave_sign = rate > 0.0 ? 1.0 : -1.0;
  for (std::size_t k = 0; k < leave_stick_marks; ++k) plan.mark_times.push_back(static_cast<double>(k) * plan.delta);
  return Status::ok();
}

namespace {

/// What the search depends on, as numbers: the step and the search's length, the contact's stick rule, the holding
/// torque in stick at two twists, and one noise-free step of the stepper from a forward and a backward slip at an
/// instant where a harmonic cutting torque is not zero (the slip dynamics: friction law, cutting torque, damping,
/// the scheme). A guard against taking the plan over other inputs than it was searched for (the host builds a run's
/// components from the tables it validated), not a proof that two inputs step the same cycle.
Status fingerprint(const ModelSystem& s, const StickRule& rule, const StochasticStepper& stepper, double dt,
                   double search_duration, std::vector<double>& key) {
  const std::size_t dof = s.contacts[0].dof;
  key = {dt, search_duration, rule.capacity.at(0), rule.mass.at(0), rule.slip_start.at(0), rule.tolerance, 0.0, 0.0};
  DRILLSIM_TRY(holding_torque(s, dof, 0.0, 0.0, key[6]));
  DRILLSIM_TRY(holding_torque(s, dof, 1.0, 0.0, key[7]));
  Workspace work;
  for (const double slip : {0.5, -0.5}) {  // rad/s (m/s) of sliding, ten stick bands and more beyond stick
    std::vector<double> q(s.dofs, 0.0), v(s.dofs, 0.0), xi(1, 0.0);
    q[dof] = 1.0;
    v[dof] = s.contacts[0].ground_speed + slip;
    DRILLSIM_TRY(step(s, stepper, 1, 0.37, dt, q.data(), v.data(), xi.data(), work));
    key.push_back(q[dof]);
    key.push_back(v[dof]);
  }
  return Status::ok();
}

}  // namespace

Status LeaveStickSearch::plan(const ModelSystem& system, const StickRule& rule, const StochasticStepper& stepper,
                              double dt, double search_duration, LeaveStickPlan& plan) {
  std::vector<double> key;
  DRILLSIM_TRY(fingerprint(system, rule, stepper, dt, search_duration, key));
  reused_ = !key_.empty() && key == key_;
  if (reused_) {
    plan = kept_;
    return Status::ok();
  }
  key_.clear();
  DRILLSIM_TRY(plan_leave_stick(system, rule, stepper, dt, search_duration, plan));
  kept_ = plan;
  key_ = std::move(key);
  return Status::ok();
}

double leave_stick_start(const LeaveStickPlan& plan, double capacity, double dt) noexcept {
  const double leave = (plan.leave_sign * capacity - plan.holding_at_zero) / plan.holding_slope;
  return leave - plan.ground_speed * (plan.delta + 1e-6 * dt);
}

void plan_chapter_cycle(const ModelSystem& s, const RandomInput* static_input, double dt, sdof::ChapterCycle& chapter,
                        std::string& why) {
  chapter = sdof::ChapterCycle{};
  // mu1 as the chapter Monte Carlo takes it: the mean of a random static coefficient, else the law's own (NaN).
  const double mu1 = static_input != nullptr ? static_input->mean(0.0) : std::nan("");
  why = sdof::chapter_cycle_refusal(s.model, s.bit_rock, s.friction, mu1);
  if (!why.empty()) return;
  sdof::ChapterCycleSettings settings;
  settings.time_step_s = dt;
  const Status found = sdof::find_chapter_cycle(*s.model, *s.bit_rock, *s.friction, mu1, settings, chapter);
  if (!found) why = found.message();
}

}  // namespace drillsim::model_mc
