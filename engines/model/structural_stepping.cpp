#include "structural_stepping.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <exception>

namespace drillsim::model_mc {

namespace {

constexpr int max_iterations = 50;
constexpr double relative_tolerance = 1e-13;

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

std::string structural_refusal(const ModelSystem& s, const std::string& integrator) {
  const std::string serve =
      "; write [integrator] plugin = \"stochastic_heun\" (or \"euler_maruyama\"), which serves it";
  if (s.first_order)
    return integrator + " steps second-order models (M q'' + C q' + K q = f) and this model is first order (M w' = f)" +
           serve;
  if (!s.controlled_dofs.empty())
    return integrator + " in monte_carlo runs models without a [controller] drive" + serve;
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

Status StructuralBlock::start(const ModelSystem& system, const StructuralPlan& plan, std::size_t samples) {
  system_ = &system;
  plan_ = &plan;
  count_ = samples;
  DRILLSIM_TRY(plan.plan->make_block(samples, block_));
  instant_ = dynamic_cast<const ForceInstantDisplacement*>(block_.get());
  if (plan.iterate && instant_ == nullptr)
    return Status::invalid(
        "[integrator]'s blocks do not state the displacement at the force instant (drillsim::"
        "ForceInstantDisplacement), which a model with a nonlinear force needs");
  const std::size_t n = system.dofs, m = plan.interfaces.size(), nf = plan.free.size();
  const std::vector<double> zero(nf * samples, 0.0);
  load_ = plan.load;
  block_->start(zero.data(), zero.data(), load_.data());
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
    slipping_.assign(samples, 0);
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
    DRILLSIM_TRY(solve_forces(at, xi));
  }
  block_->complete(forces_.data());
  instant_time_ = at;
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
  for (const ContactPoint& contact : system_->contacts) {
    // Slot c is free DOF c (every free DOF is an interface DOF); a contact is never on a driven DOF (make_system).
    const auto c = static_cast<std::size_t>(plan_->reduced[contact.dof]);
    const double h = Gv[c * m + c], scale = contact.normal_force * contact.lever_arm;
    // u0: the sliding speed at the force instant with every force of this iterate but this contact's friction.
    for (std::size_t s = 0; s < B; ++s) {
      double u = free_v_[c * B + s] - contact.ground_speed;
      for (std::size_t k = 0; k < m; ++k) u += Gv[c * m + k] * next_[k * B + s];
      target_[s] = u;
      slip_[s] = std::abs(u);  // Newton's start on the slip branch: w = |u0|
    }
    FrictionRequest request;
    request.count = B;
    request.coefficient = mu_.data();
    request.derivative = slope_.data();
    request.sliding_speed = zero_.data();  // mu(0+): the static branch holds while |u0| <= h S mu(0+)
    system_->friction->kinetic(request);
    for (std::size_t s = 0; s < B; ++s) slipping_[s] = std::abs(target_[s]) > h * scale * mu_[s] ? 1 : 0;
    request.sliding_speed = slip_.data();
    bool moved = true;
    for (int iteration = 0; iteration < max_iterations && moved; ++iteration) {
      system_->friction->kinetic(request);
      moved = false;
      for (std::size_t s = 0; s < B; ++s) {
        if (slipping_[s] == 0) continue;
        const double w = slip_[s], residual = w - std::abs(target_[s]) + h * scale * mu_[s];
        // Newton on w - |u0| + h S mu(w); the step is kept inside (w / 2, ...) so w stays on the slip branch.
        const double next = std::max(w - residual / std::max(1.0 + h * scale * slope_[s], 0.5), 0.5 * w);
        if (std::abs(next - w) > relative_tolerance * std::abs(target_[s])) moved = true;
        slip_[s] = next;
      }
    }
    if (moved)
      return Status::error(StatusCode::diverged,
                           "the friction contact's implicit slip speed at DOF " + std::to_string(contact.dof) +
                               " did not converge at t = " + std::to_string(time) +
                               " s (h F_N r |mu'| >= 1: the step is too long for the law's slope): reduce dt");
    system_->friction->kinetic(request);  // mu at the root
    for (std::size_t s = 0; s < B; ++s) {
      const double direction = target_[s] > 0.0 ? 1.0 : -1.0;
      next_[c * B + s] += slipping_[s] != 0 ? -scale * mu_[s] * direction : -target_[s] / h;
    }
  }
  return Status::ok();
}

}  // namespace drillsim::model_mc
