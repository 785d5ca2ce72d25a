#include "structural_stepping.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <exception>

namespace drillsim::model_mc {

namespace {

constexpr int max_iterations = 50;
constexpr double relative_tolerance = 1e-13;

}  // namespace

/// What contact_model = "stick_slip" decided for a contact and sample in the step (logged by commit_events()).
enum class StructuralBlock::Decision : std::uint8_t { slip, hold, leave, enter, pass, reverse };

namespace {

/// The widest |i - j| with a non-zero entry in M, C or K.
std::size_t half_bandwidth(const StructuralSystem& s) {
  std::size_t width = 0;
  const Eigen::Index n = s.mass.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (s.mass(i, j) != 0.0 || s.damping(i, j) != 0.0 || s.stiffness(i, j) != 0.0)
        width = std::max(width, static_cast<std::size_t>(i > j ? i - j : j - i));
  return width;
}

}  // namespace

std::string structural_refusal(const ModelSystem& s, const std::string& integrator, bool stick_events) {
  const std::string serve =
      "; write [integrator] plugin = \"stochastic_heun\" (or \"euler_maruyama\"), which serves it";
  if (s.first_order)
    return integrator + " steps second-order models (M q'' + C q' + K q = f) and this model is first order (M w' = f)" +
           serve;
  if (!s.controlled_dofs.empty() && !stick_events)
    return integrator + " in monte_carlo runs a [controller] drive with contact_model = \"stick_slip\" only";
  return "";
}

Status plan_structural(const ModelSystem& s, const TimeIntegrator& integrator, double dt, const std::string& dt_key,
                       double force_scale, StructuralPlan& out) {
  try {
    out = StructuralPlan{};
    // The integrator steps the free DOFs; a driven DOF d (q_d = Omega_d t from rest, q_d'' = 0) loads them with
    // -K_fd Omega_d t - C_fd Omega_d.
    const auto nf = static_cast<Eigen::Index>(s.free_dofs.size());
    out.free = s.free_dofs;
    out.reduced.assign(s.dofs, -1);
    for (std::size_t k = 0; k < s.free_dofs.size(); ++k) out.reduced[s.free_dofs[k]] = static_cast<std::ptrdiff_t>(k);
    StructuralSystem structure;
    structure.mass.resize(nf, nf), structure.damping.resize(nf, nf), structure.stiffness.resize(nf, nf);
    out.load.assign(s.free_dofs.size(), 0.0);
    out.load_rate.assign(s.free_dofs.size(), 0.0);
    for (Eigen::Index i = 0; i < nf; ++i) {
      const auto row = static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(i)]);
      for (Eigen::Index j = 0; j < nf; ++j) {
        const auto column = static_cast<Eigen::Index>(s.free_dofs[static_cast<std::size_t>(j)]);
        structure.mass(i, j) = s.mass(row, column);
        structure.damping(i, j) = s.damping(row, column);
        structure.stiffness(i, j) = s.stiffness(row, column);
      }
      out.load[static_cast<std::size_t>(i)] = s.load(row);
      for (std::size_t d = 0; d < s.driven_dofs.size(); ++d) {
        const auto column = static_cast<Eigen::Index>(s.driven_dofs[d]);
        out.load[static_cast<std::size_t>(i)] -= s.damping(row, column) * s.driven_speed[d];
        out.load_rate[static_cast<std::size_t>(i)] -= s.stiffness(row, column) * s.driven_speed[d];
      }
    }
    structure.half_bandwidth = half_bandwidth(structure);
    const auto excitation = static_cast<std::size_t>(out.reduced[s.excitation_dof]);  // never driven (make_system)
    out.iterate = s.nonlinear || !s.contacts.empty();
    if (out.iterate) {
      // f(q, q', t) may act on every DOF, a contact couples through M: each free DOF is an interface DOF.
      for (std::size_t i = 0; i < s.free_dofs.size(); ++i) out.interfaces.push_back(i);
      out.excitation_slot = excitation;
    } else {
      out.interfaces.push_back(excitation);
    }
    structure.interface_dofs = out.interfaces;
    out.force_floor = relative_tolerance * (std::isfinite(force_scale) ? force_scale : 0.0);
    return integrator.plan(structure, dt, dt_key, out.plan);
  } catch (const std::exception& error) {
    return Status::invalid(std::string("[integrator]: ") + error.what());
  }
}

Status StructuralBlock::start(const ModelSystem& system, const StructuralPlan& plan, std::size_t samples,
                              const StructuralStick* stick, const double* displacement, const double* velocity) {
  system_ = &system;
  plan_ = &plan;
  count_ = samples;
  stick_ = stick != nullptr ? *stick : StructuralStick{};
  if (stick_.block != nullptr && (!plan.iterate || stick_.rule == nullptr))
    return Status::invalid("stick events on the structural path need a model with a friction contact");
  DRILLSIM_TRY(plan.plan->make_block(samples, block_));
  instant_ = dynamic_cast<const ForceInstantDisplacement*>(block_.get());
  if (plan.iterate && instant_ == nullptr)
    return Status::invalid(
        "[integrator]'s blocks do not state the displacement at the force instant (drillsim::"
        "ForceInstantDisplacement), which a model with a nonlinear force needs");
  const std::size_t n = system.dofs, m = plan.interfaces.size(), nf = plan.free.size();
  std::vector<double> q0(nf * samples, 0.0), v0(nf * samples, 0.0);
  for (std::size_t k = 0; k < nf; ++k)
    for (std::size_t s = 0; s < samples; ++s) {
      if (displacement != nullptr) q0[k * samples + s] = displacement[plan.free[k] * samples + s];
      if (velocity != nullptr) v0[k * samples + s] = velocity[plan.free[k] * samples + s];
    }
  load_ = plan.load;
  // A drive torque acts from t = 0: into the starting acceleration with it (InterfaceStart), where the block can.
  auto* interface_start = dynamic_cast<InterfaceStart*>(block_.get());
  if (stick_.drive.values != nullptr && interface_start == nullptr)
    return Status::invalid(
        "[integrator]'s blocks cannot start with interface forces (drillsim::InterfaceStart), which a [controller]'s "
        "motor torque needs");
  if (stick_.drive.values != nullptr) {
    std::vector<double> forces(m * samples, 0.0);
    const auto top = static_cast<std::size_t>(plan.reduced[stick_.drive.dof]);
    std::copy_n(stick_.drive.values, samples, forces.data() + top * samples);
    interface_start->start_with_forces(q0.data(), v0.data(), load_.data(), forces.data());
  } else {
    block_->start(q0.data(), v0.data(), load_.data());
  }
  instant_time_ = 0.0;
  forces_.assign(m * samples, 0.0);
  if (plan.iterate) {
    next_.assign(m * samples, 0.0);
    free_q_.assign(m * samples, 0.0);
    free_v_.assign(m * samples, 0.0);
    q_.assign(n * samples, 0.0);
    v_.assign(n * samples, 0.0);
    f_.assign(n * samples, 0.0);
    converged_.assign(samples, 0);
    slip_.assign(samples, 0.0);
    target_.assign(samples, 0.0);
    mu_.assign(samples, 0.0);
    slope_.assign(samples, 0.0);
    zero_.assign(samples, 0.0);
    direction_.assign(samples, 0.0);
    lock_.assign(samples, 0.0);
    select_.assign(samples, 0);
    slipping_.assign(samples, 0);
    friction_.assign(samples, 0.0);
  }
  if (stick_.block != nullptr) {
    const std::size_t values = system.contacts.size() * samples;
    mode_.assign(values, 0);
    leave_direction_.assign(values, 0);
    fraction_.assign(values, 1.0);
    holding_.assign(values, 0.0);
    lock_end_.assign(values, 0.0);
    lock_previous_.assign(values, 0.0);
    held_.assign(samples, 0);
    position_.assign(samples, 0.0);
    // Per-sample coefficients (set_sample_friction): sample s's law is the law at static coefficient
    // mu_s[s] - shift[s], plus shift[s] (eq 4.8's mu2 made random), as on the stochastic path.
    shifted_static_.clear();
    if (!stick_.block->capacity.empty()) {
      if (stick_.block->capacity.size() != system.contacts.size() * samples ||
          stick_.block->static_coefficient.size() != samples || stick_.block->kinetic_shift.size() != samples)
        return Status::invalid("the per-sample friction coefficients are not sized for this block");
      shifted_static_.resize(samples);
      for (std::size_t s = 0; s < samples; ++s)
        shifted_static_[s] = stick_.block->static_coefficient[s] - stick_.block->kinetic_shift[s];
    }
    for (std::size_t k = 0; k < system.contacts.size(); ++k)
      for (std::size_t s = 0; s < samples; ++s)
        lock_previous_[k * samples + s] = (velocity != nullptr ? velocity[system.contacts[k].dof * samples + s] : 0.0) -
                                          system.contacts[k].ground_speed;
  }
  return Status::ok();
}

Status StructuralBlock::step(double time, const double* xi) {
  const double at = time + plan_->plan->force_instant() * plan_->plan->dt();
  for (std::size_t i = 0; i < load_.size(); ++i) load_[i] = plan_->load[i] + at * plan_->load_rate[i];
  block_->predict(load_.data());
  if (!plan_->iterate) {
    std::copy(xi, xi + count_, forces_.begin());  // the one interface DOF: the excitation
  } else {
    xi_ = xi;
    DRILLSIM_TRY(solve_forces(at, xi));
  }
  block_->complete(forces_.data());
  instant_time_ = at;
  if (stick_.block != nullptr) DRILLSIM_TRY(commit_events(at));
  return Status::ok();
}

void StructuralBlock::displacement(std::size_t dof, double* out) const noexcept {
  const std::ptrdiff_t k = plan_->reduced[dof];
  if (k >= 0) return block_->displacement(static_cast<std::size_t>(k), out);
  std::fill(out, out + count_, driven_speed(dof) * instant_time_);
}

void StructuralBlock::velocity(std::size_t dof, double* out) const noexcept {
  const std::ptrdiff_t k = plan_->reduced[dof];
  if (k >= 0) return block_->velocity(static_cast<std::size_t>(k), out);
  std::fill(out, out + count_, driven_speed(dof));
}

double StructuralBlock::driven_speed(std::size_t dof) const noexcept {
  for (std::size_t d = 0; d < system_->driven_dofs.size(); ++d)
    if (system_->driven_dofs[d] == dof) return system_->driven_speed[d];
  return 0.0;
}

// The fixed point g = -f(q_free + G_q g, q'_free + G_v g, t) + e xi, per sample, from last step's g. A sample's
// forces freeze once its own update is below tolerance, so its result does not depend on the others in the block.
Status StructuralBlock::solve_forces(double time, const double* xi) {
  const std::size_t m = plan_->interfaces.size(), B = count_;
  const double* Gq = instant_->displacement_gain();
  const double* Gv = plan_->plan->velocity_gain();
  for (std::size_t j = 0; j < m; ++j) {
    std::copy_n(instant_->free_displacement(j), B, free_q_.data() + j * B);
    std::copy_n(block_->free_velocity(j), B, free_v_.data() + j * B);
  }
  std::fill(converged_.begin(), converged_.end(), 0);
  std::size_t open = B;
  for (int iteration = 0; iteration < max_iterations && open > 0; ++iteration) {
    // The interface DOFs are all DOFs (plan_structural), so slot j is DOF j.
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t s = 0; s < B; ++s) {
        double q = free_q_[j * B + s], v = free_v_[j * B + s];
        for (std::size_t k = 0; k < m; ++k) {
          q += Gq[j * m + k] * forces_[k * B + s];
          v += Gv[j * m + k] * forces_[k * B + s];
        }
        q_[plan_->free[j] * B + s] = q;
        v_[plan_->free[j] * B + s] = v;
      }
    for (std::size_t d = 0; d < system_->driven_dofs.size(); ++d)
      for (std::size_t s = 0; s < B; ++s) {
        q_[system_->driven_dofs[d] * B + s] = system_->driven_speed[d] * time;
        v_[system_->driven_dofs[d] * B + s] = system_->driven_speed[d];
      }
    if (system_->nonlinear) {
      ForceBlock request;
      request.samples = B;
      request.time = time;
      request.displacement = q_.data();
      request.velocity = v_.data();
      request.force = f_.data();
      DRILLSIM_TRY(system_->model->nonlinear_force(request));
    }
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t s = 0; s < B; ++s)
        next_[j * B + s] =
            (system_->nonlinear ? -f_[plan_->free[j] * B + s] : 0.0) + (j == plan_->excitation_slot ? xi[s] : 0.0);
    if (stick_.drive.values != nullptr) {
      // The motor torque held over the step on its (lumped, free) DOF: part of that DOF's interface force.
      double* row = next_.data() + static_cast<std::size_t>(plan_->reduced[stick_.drive.dof]) * B;
      for (std::size_t s = 0; s < B; ++s) row[s] += stick_.drive.values[s];
    }
    if (!system_->contacts.empty()) DRILLSIM_TRY(solve_contacts(time));
    for (std::size_t s = 0; s < B; ++s) {
      if (converged_[s] != 0) continue;
      double change = 0.0, size = 0.0;
      for (std::size_t j = 0; j < m; ++j) {
        change = std::max(change, std::abs(next_[j * B + s] - forces_[j * B + s]));
        size = std::max(size, std::abs(next_[j * B + s]));
        forces_[j * B + s] = next_[j * B + s];
      }
      if (!std::isfinite(change))
        return Status::error(StatusCode::diverged,
                             "a sample's state is not finite at t = " + std::to_string(time) + " s: reduce dt");
      if (change <= relative_tolerance * size + plan_->force_floor) {
        converged_[s] = 1;
        --open;
      }
    }
  }
  if (open > 0)
    return Status::error(StatusCode::diverged,
                         "the nonlinear force's fixed point at the force instant did not converge in " +
                             std::to_string(max_iterations) + " iterations at t = " + std::to_string(time) +
                             " s (|G_q df/dq + G_v df/dq'| >= 1: the step does not resolve the force's tangent): "
                             "reduce dt");
  return Status::ok();
}

Status StructuralBlock::solve_contacts(double time) {
  const std::size_t m = plan_->interfaces.size(), B = count_;
  const double* Gv = plan_->plan->velocity_gain();
  for (std::size_t k = 0; k < system_->contacts.size(); ++k) {
    const ContactPoint& contact = system_->contacts[k];
    // Slot c is free DOF c (every free DOF is an interface DOF); a contact is never on a driven DOF (make_system).
    const auto c = static_cast<std::size_t>(plan_->reduced[contact.dof]);
    if (contact.law == ContactPoint::Law::bit_rock) {
      // A bit's cutting torque (eq 4.7), explicit in the fixed point: a in stick, a + b sin(omega_1 t) in slip.
      const double held = cutting_torque(*system_, contact, time, true);
      const double slipping = cutting_torque(*system_, contact, time, false);
      if (!std::isfinite(held) || !std::isfinite(slipping))
        return Status::failure("the [bit_rock] law failed at t = " + std::to_string(time) + " s");
      for (std::size_t s = 0; s < B; ++s)
        next_[c * B + s] += stick_.block != nullptr && stick_.block->contacts[k].sticking(s) ? held : slipping;
    }
    // u0: the sliding speed at the force instant with every force of this iterate but this contact's friction.
    for (std::size_t s = 0; s < B; ++s) {
      double u = free_v_[c * B + s] - contact.ground_speed;
      for (std::size_t k = 0; k < m; ++k) u += Gv[c * m + k] * next_[k * B + s];
      target_[s] = u;
    }
    // The direction the friction opposes: sgn(u0) for the slip-only rule (set-valued at u = 0); with stick events a
    // slipping sample's slip direction (the kinetic friction of eq 3.7, see slip_friction), a sticking one's is unused.
    const stick_slip::ContactBlock* state = stick_.block != nullptr ? &stick_.block->contacts[k] : nullptr;
    for (std::size_t s = 0; s < B; ++s) {
      direction_[s] = state != nullptr ? static_cast<double>(state->direction(s)) : (target_[s] > 0.0 ? 1.0 : -1.0);
      select_[s] = state == nullptr || (converged_[s] == 0 && !state->sticking(s)) ? 1 : 0;
    }
    DRILLSIM_TRY(slip_friction(k, c, time, state == nullptr));
    if (state != nullptr) {
      DRILLSIM_TRY(stick_contact(k, c, time));
      continue;
    }
    for (std::size_t s = 0; s < B; ++s) next_[c * B + s] += friction_[s];
  }
  return Status::ok();
}

Status StructuralBlock::stick_contact(std::size_t k, std::size_t c, double time) {
  const std::size_t m = plan_->interfaces.size(), B = count_;
  const ContactPoint& contact = system_->contacts[k];
  const stick_slip::ContactBlock& state = stick_.block->contacts[k];
  const double* L = plan_->plan->lock_gain();
  const double* A = plan_->plan->acceleration_gain();
  const double* free_lock = block_->free_lock_speed(c);
  const double* free_acceleration = block_->free_acceleration(c);
  const double lock_gain = L[c * m + c], acceleration_gain = A[c * m + c];
  const bool per_sample = !shifted_static_.empty();
  const bool excited = c == plan_->excitation_slot && xi_ != nullptr;
  for (std::size_t s = 0; s < B; ++s) {
    if (converged_[s] != 0) continue;  // its forces are frozen, and so are its decisions (any block layout)
    // The lock speed and the acceleration with every force of this iterate but this contact's friction.
    double lock = free_lock[s] - contact.ground_speed, acceleration = free_acceleration[s];
    for (std::size_t j = 0; j < m; ++j) {
      lock += L[c * m + j] * next_[j * B + s];
      acceleration += A[c * m + j] * next_[j * B + s];
    }
    // r: the friction that would zero the acceleration, negated, less the random force (eq 3.6 / 4.22).
    const double required = acceleration / acceleration_gain - (excited ? xi_[s] : 0.0);
    const double hold = -lock / lock_gain;  // the constraint force that keeps the lock speed at the ground's
    const std::size_t at = k * B + s;
    // eq 4.21's capacity F_N r mu1 and eq 4.8's F_N r mu2(0+), of the sample's coefficients when they are random.
    const double capacity = per_sample ? stick_.block->capacity[at] : stick_.rule->capacity[k];
    const double slip_start = per_sample ? stick_.block->slip_start[at] : stick_.rule->slip_start[k];
    holding_[at] = required;
    fraction_[at] = 1.0;
    double friction = friction_[s];
    if (state.sticking(s)) {
      const stick_slip::Located event =
          state.locate_stick(stick_.block->required[at], required, capacity, capacity);  // eq 4.23
      if (event.event == stick_slip::Event::leave_stick) {
        mode_[at] = static_cast<std::uint8_t>(Decision::leave);
        leave_direction_[at] = static_cast<std::int8_t>(event.direction);
        fraction_[at] = event.fraction;
        friction = -slip_start * event.direction;  // the kinetic friction at 0+ opposes the new slip (eq 4.8)
      } else {
        mode_[at] = static_cast<std::uint8_t>(Decision::hold);
        friction = hold;
      }
    } else {
      const stick_slip::Located event = state.locate_slip(s, lock_previous_[at], lock + lock_gain * friction);
      fraction_[at] = event.fraction;
      if (event.event == stick_slip::Event::reach_band) {
        const bool holds = stick_slip::holds(required, capacity);  // eq 4.21
        mode_[at] = static_cast<std::uint8_t>(holds ? Decision::enter : Decision::pass);
        if (holds) friction = hold;
      } else {
        mode_[at] =
            static_cast<std::uint8_t>(event.event == stick_slip::Event::reverse ? Decision::reverse : Decision::slip);
      }
    }
    friction_[s] = friction;
    lock_[s] = lock;
  }
  // A reversal (u crossed zero in slip, disarmed): the friction changes sign with u within the step (eq 3.7's
  // sgn(u)), the kinetic friction along the new direction solved again, as torsional_monte_carlo does; a step that
  // kept the old direction's friction would push the bit on past zero (0.42 rad/s of lock speed in one step on the
  // chapter 3 FEM at dt = 2e-4 s), arming it for a slip the noise alone started.
  bool reversed = false;
  for (std::size_t s = 0; s < B; ++s) {
    select_[s] = converged_[s] == 0 && static_cast<Decision>(mode_[k * B + s]) == Decision::reverse ? 1 : 0;
    if (select_[s] != 0) direction_[s] = -direction_[s], reversed = true;
  }
  if (reversed) DRILLSIM_TRY(slip_friction(k, c, time, false));
  for (std::size_t s = 0; s < B; ++s) {
    if (converged_[s] != 0) continue;
    const std::size_t at = k * B + s;
    const auto decision = static_cast<Decision>(mode_[at]);
    lock_end_[at] =
        decision == Decision::hold || decision == Decision::enter ? 0.0 : lock_[s] + lock_gain * friction_[s];
    next_[c * B + s] += friction_[s];
  }
  return Status::ok();
}

Status StructuralBlock::commit_events(double time) {
  const std::size_t B = count_;
  const double dt = plan_->plan->dt();
  // The lock speed belongs to the step's middle (central difference) or end (Newmark): time + dt (1 + f) / 2 - f dt
  // from the force instant `time` at fraction f of the step.
  const double instant = plan_->plan->force_instant();
  const double lock_time = time + dt * (0.5 * (1.0 + instant) - instant);
  try {
    for (std::size_t k = 0; k < system_->contacts.size(); ++k) {
      const auto c = static_cast<std::size_t>(plan_->reduced[system_->contacts[k].dof]);
      stick_slip::ContactBlock& state = stick_.block->contacts[k];
      block_->displacement(c, position_.data());
      for (std::size_t s = 0; s < B; ++s) {
        const std::size_t at = k * B + s;
        held_[s] = 0;
        switch (static_cast<Decision>(mode_[at])) {
          case Decision::hold:
            stick_.block->required[at] = holding_[at];
            held_[s] = 1;
            break;
          case Decision::leave:
            state.leave_stick(s, std::max(0.0, time - (1.0 - fraction_[at]) * dt), position_[s], leave_direction_[at]);
            state.track(s, lock_end_[at]);
            break;
          case Decision::enter:
            state.enter_stick(s, lock_time - (1.0 - fraction_[at]) * dt, position_[s]);
            stick_.block->required[at] = holding_[at];
            held_[s] = 1;
            break;
          case Decision::pass: state.pass_band(s); break;
          case Decision::reverse:
            state.reverse(s);
            state.track(s, lock_end_[at]);
            break;
          case Decision::slip: state.track(s, lock_end_[at]); break;
        }
        lock_previous_[at] = lock_end_[at];
      }
      block_->hold(c, held_.data());
    }
  } catch (const std::exception& error) {
    return Status::failure(std::string("monte_carlo stick events: ") + error.what());
  }
  return Status::ok();
}

Status StructuralBlock::slip_friction(std::size_t k, std::size_t c, double time, bool set_valued) {
  const ContactPoint& contact = system_->contacts[k];
  const std::size_t m = plan_->interfaces.size(), B = count_;
  const double h = plan_->plan->velocity_gain()[c * m + c], scale = contact.normal_force * contact.lever_arm;
  FrictionRequest request;
  request.count = B;
  request.coefficient = mu_.data();
  request.derivative = slope_.data();
  request.sliding_speed = zero_.data();  // mu(0+): the static branch holds while |u0| <= h S mu(0+)
  // Per-sample coefficients: the law at the sample's shifted static coefficient, plus its kinetic shift (the same
  // law set_sample_friction gives the stochastic path; the slope is the law's, the shift being constant in |u|).
  const bool per_sample = !shifted_static_.empty();
  if (per_sample) request.static_coefficient = shifted_static_.data();
  const auto evaluate = [&] {
    system_->friction->kinetic(request);
    if (per_sample)
      for (std::size_t s = 0; s < B; ++s) mu_[s] += stick_.block->kinetic_shift[s];
  };
  evaluate();
  // Per selected sample, with d = direction_ and the speed along it a = d u0, the branch: 0 static (set_valued and
  // a <= h S mu(0+): the set-valued friction holds u = 0), 1 slip along d (w = a - h S mu(w) > 0, u = d w), 2 slip
  // past zero (not set_valued and a <= h S mu(0+): w = h S mu(w) - a > 0, u = -d w). Not set_valued is the kinetic
  // friction -d S mu2(|u|) of eq 3.7 with contact_model = "stick_slip": a static branch there would hold a slipping
  // bit whenever |r + xi| <= S mu(0+), a stick with the noise xi in its hold test (eq 3.9's xi acting in stick),
  // which the held-stick rule keeps out (eq 4.22) and the contact state does not count as stick.
  for (std::size_t s = 0; s < B; ++s) {
    const double capacity = h * scale * mu_[s], along = direction_[s] * target_[s];
    slipping_[s] = select_[s] == 0 ? 0 : (along > capacity ? 1 : (set_valued ? 0 : 2));
    slip_[s] = along > capacity ? along : capacity - along;  // Newton's start: the root at mu = mu(0+)
  }
  request.sliding_speed = slip_.data();
  bool moved = true;
  for (int iteration = 0; iteration < max_iterations && moved; ++iteration) {
    evaluate();
    moved = false;
    for (std::size_t s = 0; s < B; ++s) {
      if (slipping_[s] == 0) continue;
      const double branch = slipping_[s] == 1 ? 1.0 : -1.0, along = direction_[s] * target_[s];
      const double w = slip_[s], residual = w - branch * (along - h * scale * mu_[s]);
      // Newton on w - branch (a - h S mu(w)); the step is kept inside (w / 2, ...) so w stays on its branch.
      const double next = std::max(w - residual / std::max(1.0 + branch * h * scale * slope_[s], 0.5), 0.5 * w);
      // The scale of the speeds: |u0| on the slip branch (the slip-only rule's); past zero |u0| + w >= h S mu2(w)
      // (w alone vanishes where a nears h S mu(0+), below the rounding of a).
      if (std::abs(next - w) > relative_tolerance * (std::abs(target_[s]) + (slipping_[s] == 1 ? 0.0 : w)))
        moved = true;
      slip_[s] = next;
    }
  }
  if (moved)
    return Status::error(StatusCode::diverged,
                         "the friction contact's implicit slip speed at DOF " + std::to_string(contact.dof) +
                             " did not converge at t = " + std::to_string(time) +
                             " s (h F_N r |mu'| >= 1: the step is too long for the law's slope): reduce dt");
  evaluate();  // mu at the root
  for (std::size_t s = 0; s < B; ++s)
    if (select_[s] != 0) friction_[s] = slipping_[s] != 0 ? -scale * mu_[s] * direction_[s] : -target_[s] / h;
  return Status::ok();
}

}  // namespace drillsim::model_mc
