#include "newmark_sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sampler_kernels.hpp"

namespace drillsim::at {

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

}  // namespace

NewmarkSampler::NewmarkSampler(const BitSystem& system, const NewmarkStep& step, const StaticState& initial,
                               SamplerSettings settings)
    : system_(system), step_(step), initial_(initial), settings_(std::move(settings)) {
  if (!simd_level_supported(settings_.simd_level))
    throw std::invalid_argument(std::string("NewmarkSampler: this CPU lacks the instruction set ") +
                                simd_level_name(settings_.simd_level));
  const std::size_t n = system_.dofs;
  const double dt = step_.dt();
  g_axial_.assign(n, 0.0);
  g_torsional_.assign(n, 0.0);
  g_axial_[system_.bit_axial] = 1.0;
  g_torsional_[system_.bit_torsional] = 1.0;
  step_.effective_mass().solve(g_axial_.data(), 1);
  step_.effective_mass().solve(g_torsional_.data(), 1);
  a_aa_ = 0.25 * dt * dt * g_axial_[system_.bit_axial];
  a_at_ = 0.25 * dt * dt * g_torsional_[system_.bit_axial];
  b_ta_ = 0.5 * dt * g_axial_[system_.bit_torsional];
  b_tt_ = 0.5 * dt * g_torsional_[system_.bit_torsional];
  coupled_ = std::abs(a_at_) > 1e-13 * std::abs(a_aa_) || std::abs(b_ta_) > 1e-13 * std::abs(b_tt_);
  if (system_.controlled) {
    if (settings_.controller == nullptr)
      throw std::invalid_argument("NewmarkSampler: the model's top is controlled and no controller is attached");
    const auto top = static_cast<Eigen::Index>(system_.top);
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(n); ++j) {
      if (system_.stiffness(top, j) != 0.0) top_stiffness_.emplace_back(j, system_.stiffness(top, j));
      if (system_.damping(top, j) != 0.0) top_damping_.emplace_back(j, system_.damping(top, j));
    }
    // 1_t' M over the torsional DOFs (the model's DOFs in rad): the angular momentum of string and drive.
    const std::vector<DofInfo> dofs = system_.model->dofs();
    torsional_momentum_.assign(n, 0.0);
    torsional_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) torsional_[i] = i < dofs.size() && dofs[i].unit == "rad" ? 1 : 0;
    for (std::size_t i = 0; i < n; ++i)
      if (torsional_[i] != 0)
        for (std::size_t j = 0; j < n; ++j)
          torsional_momentum_[j] += system_.mass(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  }
  bridge_.assign(n, 0.0);
  bridge_force_.assign(n, 0.0);
  if (settings_.noise.white && settings_.noise.spectral_density > 0.0) {
    bridge_[settings_.noise_dof] =
        std::sqrt(two_pi * settings_.noise.spectral_density) * dt * std::sqrt(dt) / std::sqrt(12.0);  // eq 5.34
    step_.mass_factor().solve(bridge_.data(), 1);
    const Eigen::Map<const Eigen::VectorXd> b(bridge_.data(), static_cast<Eigen::Index>(n));
    Eigen::Map<Eigen::VectorXd>(bridge_force_.data(), static_cast<Eigen::Index>(n)) =
        step_.damping() * b + 0.5 * dt * (step_.stiffness() * b);
  }
}

Status NewmarkSampler::run(std::uint64_t first_sample, std::size_t count, double* out) const {
  const std::size_t block = std::max<std::size_t>(1, settings_.block);
  for (std::size_t begin = 0; begin < count; begin += block) {
    const std::size_t b = std::min(block, count - begin);
    DRILLSIM_TRY(run_block(first_sample + begin, b, out + begin * values_per_sample()));
  }
  return Status::ok();
}

Status NewmarkSampler::run_block(std::uint64_t first_sample, std::size_t B, double* out) const {
  const std::size_t n = system_.dofs, ba = system_.bit_axial, bt = system_.bit_torsional;
  const double dt = step_.dt(), half = 0.5 * dt, quarter = 0.25 * dt * dt, omega_top = system_.top_speed;
  const std::size_t records = settings_.record_steps.size(), values = values_per_sample();
  const bool bridged = bridge_[settings_.noise_dof] != 0.0;

  std::vector<double> q(n * B), v(n * B, 0.0), r(n * B);
  for (std::size_t i = 0; i < n; ++i)
    std::fill(q.begin() + static_cast<std::ptrdiff_t>(i * B), q.begin() + static_cast<std::ptrdiff_t>((i + 1) * B),
              initial_.displacement(static_cast<Eigen::Index>(i)));
  std::vector<double> wob(B, initial_.bit.weight_on_bit), tob(B, initial_.bit.torque_on_bit);
  std::vector<double> noise(B), bridge_normal(B), noise_state(B * settings_.excitation->state_size(), 0.0);
  std::array<std::vector<double>, 4> bridge_draws;
  for (auto& d : bridge_draws) d.assign(B, 0.0);
  // Newton scratch.
  std::vector<double> d_pred(B), w_pred(B), d_try(B), w_try(B), d_acc(B), w_acc(B), norm(B), dir_d(B), dir_w(B),
      lambda(B), W(B), T(B), Wd(B), Td(B), Tw(B), speed(B), accepted_x(B), accepted_y(B), phase(B),
      newton_scratch(7 * B);
  const SimdLevel level = settings_.simd_level;

  RandomRequest request;
  request.seed = settings_.seed;
  request.stream = settings_.noise_stream;
  request.first_sample = first_sample;
  request.sample_count = B;
  request.dt = dt;
  request.state = noise_state.empty() ? nullptr : noise_state.data();
  request.values = noise.data();

  BitRockRequest law;
  law.count = B;
  law.top_speed = omega_top;
  law.depth_of_cut = d_try.data();
  law.angular_velocity = speed.data();
  law.friction = system_.friction;
  law.weight_on_bit = W.data();
  law.torque_on_bit = T.data();
  law.weight_on_bit_slope = Wd.data();
  law.torque_on_bit_slope = Td.data();
  law.torque_on_bit_speed_slope = Tw.data();

  std::size_t next_record = 0;
  auto record = [&](std::size_t step) {
    while (next_record < records && settings_.record_steps[next_record] == step) {
      for (std::size_t s = 0; s < B; ++s) {
        out[s * values + next_record] = q[ba * B + s];
        out[s * values + records + next_record] = omega_top + v[bt * B + s];
      }
      ++next_record;
    }
  };
  record(0);

  const double* F0 = system_.load.data();
  // The controlled top's drive, per sample (SoA): what the controller reads and sets, and its state.
  const bool controlled = system_.controlled;
  const Controller* controller = settings_.controller;
  const std::size_t top = system_.top;
  std::vector<double> top_speed, surface_torque, motor_torque, surface_start, control_state, speed_error(B, 0.0),
      torque_change(B, 0.0);
  std::vector<std::uint64_t> saturation(B, 0), stuck(B, 0);
  DelayLine bit_speed_line;
  auto measure = [&]() {  // top speed and T_s = (K q + C v - F0)_top at the last completed instant
    for (std::size_t s = 0; s < B; ++s) {
      double torque = -F0[top];
      for (const auto& [j, value] : top_stiffness_) torque += value * q[j * B + s];
      for (const auto& [j, value] : top_damping_) torque += value * v[j * B + s];
      surface_torque[s] = torque;
      top_speed[s] = omega_top + v[top * B + s];
    }
  };
  if (controlled) {
    top_speed.assign(B, 0.0), surface_torque.assign(B, 0.0), motor_torque.assign(B, 0.0);
    control_state.assign(B * controller->state_size(), 0.0);
    measure();
    surface_start = surface_torque;
    // The static state is steady rotation at the set speed with the drive holding (K q0 - F0)_top = T_s(0).
    DRILLSIM_TRY(controller->initialise(B, surface_start.data(), control_state.data()));
    if (controller->uses_bit_speed()) {
      const std::vector<double> initial_speed(B, omega_top);
      bit_speed_line = DelayLine(B, settings_.bit_speed_delay_steps, initial_speed.data());
    }
  }
  ControllerBlock drive;
  drive.samples = B;
  drive.dt = dt;
  drive.top_speed = top_speed.data();
  drive.surface_torque = surface_torque.data();
  drive.state = control_state.data();
  drive.motor_torque = motor_torque.data();
  drive.saturation_steps = saturation.data();
  std::vector<double> bit_speed(controlled ? B : 0);
  kernels::RowTerms terms;
  terms.load = F0;
  terms.dt = dt, terms.half = half;
  terms.bridge_force = bridged ? bridge_force_.data() : nullptr;
  terms.bridge_normal = bridge_normal.data();
  terms.noise_dof = settings_.noise_dof, terms.axial = ba, terms.torsional = bt, terms.top = top;
  terms.noise = noise.data(), terms.wob = wob.data(), terms.tob = tob.data();
  kernels::NewtonBlock newton;
  newton.count = B;
  newton.a_aa = a_aa_, newton.a_at = a_at_, newton.b_ta = b_ta_, newton.b_tt = b_tt_;
  newton.d_pred = d_pred.data(), newton.w_pred = w_pred.data();
  newton.W = W.data(), newton.T = T.data(), newton.Wd = Wd.data(), newton.Td = Td.data(), newton.Tw = Tw.data();
  newton.d_try = d_try.data(), newton.w_try = w_try.data(), newton.d_acc = d_acc.data(), newton.w_acc = w_acc.data();
  newton.norm = norm.data(), newton.accepted_x = accepted_x.data(), newton.accepted_y = accepted_y.data();
  newton.dir_d = dir_d.data(), newton.dir_w = dir_w.data(), newton.lambda = lambda.data();
  newton.wob = wob.data(), newton.tob = tob.data(), newton.phase = phase.data(), newton.scratch = newton_scratch.data();
  for (std::size_t step = 1; step <= settings_.steps; ++step) {
    if (controlled) {  // the motor torque over [t_n, t_n+1] from the measurements at t_n
      measure();
      for (std::size_t s = 0; s < B; ++s)
        torque_change[s] = std::max(torque_change[s], std::abs(surface_torque[s] - surface_start[s]));
      drive.time = static_cast<double>(step - 1) * dt;
      if (controller->uses_bit_speed()) {
        for (std::size_t s = 0; s < B; ++s) bit_speed[s] = omega_top + v[bt * B + s];
        drive.bit_speed = bit_speed_line.push(bit_speed.data());
      }
      DRILLSIM_TRY(controller->control(drive));
    }
    request.step = step;
    DRILLSIM_TRY(settings_.excitation->draw(request));
    if (bridged) {
      if ((step - 1) % 4 == 0)
        for (std::size_t s = 0; s < B; ++s) {
          const auto z = standard_normals({settings_.seed, settings_.bridge_stream, first_sample + s, (step - 1) / 4});
          for (std::size_t k = 0; k < 4; ++k) bridge_draws[k][s] = z[k];
        }
      for (std::size_t s = 0; s < B; ++s) bridge_normal[s] = bridge_draws[(step - 1) % 4][s];
    }
    // Right side of eq 5.33 in the unknown v' - v, without the end-of-step bit forces, and its E0 solve.
    terms.motor_torque = controlled ? motor_torque.data() : nullptr;
    kernels::right_side_forward(level, step_.damping_impulse(), step_.stiffness_impulse(), step_.effective_mass(),
                                q.data(), v.data(), terms, r.data(), B);
    // The backward sweep of the E0 solve as far as the bit's rows (the last of the bar's DOFs): the rows above
    // them are swept after the bit solve, each with its predictor and corrector while it is in L1.
    const std::size_t bit_rows = std::min(ba, bt);
    kernels::backward_rows(level, step_.effective_mass(), r.data(), B, bit_rows, n);
    // Predictor without the new bit forces, v* = v + r, q* = q + dt/2 (v + v*) + b P: at the bit's two DOFs here
    // (the same expressions as advance_row in sampler_kernels.inc), at every DOF with the corrector after the
    // bit solve.
    const double bridge_axial = bridged ? bridge_[ba] : 0.0;
    // Implicit bit state: start from the predictor corrected with the previous step's forces.
    for (std::size_t s = 0; s < B; ++s) {
      d_pred[s] = q[ba * B + s] + (half * (2.0 * v[ba * B + s] + r[ba * B + s]) + bridge_axial * bridge_normal[s]);
      w_pred[s] = omega_top + (v[bt * B + s] + r[bt * B + s]);
      d_try[s] = d_pred[s] - a_aa_ * wob[s] - a_at_ * tob[s];
      w_try[s] = w_pred[s] - b_ta_ * wob[s] - b_tt_ * tob[s];
      phase[s] = 0.0;
      lambda[s] = 1.0;
    }
    bool all_done = false;
    for (std::size_t iteration = 0; iteration < settings_.max_newton_iterations && !all_done; ++iteration) {
      for (std::size_t s = 0; s < B; ++s) speed[s] = w_try[s] > 0.0 ? w_try[s] : 0.0;  // +0.0: slip torque at rest
      DRILLSIM_TRY(system_.law->evaluate(law));
      const kernels::NewtonPass pass = kernels::newton_pass(level, newton);
      if (pass.failed < B)
        return Status::error(StatusCode::not_converged,
                             "Monte Carlo: the implicit bit-rock solve found no descent at t = " +
                                 number(static_cast<double>(step) * dt) + " s (sample " +
                                 std::to_string(first_sample + pass.failed) + "); reduce [solver] dt");
      all_done = pass.all_converged;
    }
    if (!all_done)
      return Status::error(StatusCode::not_converged,
                           "Monte Carlo: the implicit bit-rock solve did not converge in " +
                               std::to_string(settings_.max_newton_iterations) + " Newton iterations at t = " +
                               number(static_cast<double>(step) * dt) + " s; reduce [solver] dt");
    // Stick (no back-rotation): omega' = 0 and the torque is the reaction that holds the bit.
    for (std::size_t s = 0; s < B; ++s) {
      if (w_acc[s] >= 0.0) continue;
      if (coupled_)
        return Status::failure(
            "Monte Carlo: the bit sticks but the model couples the bit's axial and torsional "
            "DOFs through E0^-1; stick is implemented for decoupled fields only");
      w_acc[s] = 0.0;
      tob[s] = (w_pred[s] - b_ta_ * wob[s]) / b_tt_;
    }
    // Predictor at every DOF, then the corrector: the end-of-step bit forces through the fixed E0^-1 columns.
    kernels::Advance advance;
    advance.q = q.data(), advance.v = v.data(), advance.r = r.data();
    advance.bridge = bridged ? bridge_.data() : nullptr, advance.bridge_normal = bridge_normal.data();
    advance.g_axial = g_axial_.data(), advance.g_torsional = g_torsional_.data();
    advance.wob = wob.data(), advance.tob = tob.data();
    advance.half = half, advance.quarter = quarter, advance.count = B;
    kernels::advance_rows(level, advance, bit_rows, n);
    kernels::backward_rows_and_advance(level, step_.effective_mass(), advance, 0, bit_rows);
    // Exact bit values (the corrector reproduces them to rounding).
    for (std::size_t s = 0; s < B; ++s) {
      q[ba * B + s] = d_acc[s];
      v[bt * B + s] = w_acc[s] - omega_top;
    }
    if (step > settings_.analysis_start_step) {
      for (std::size_t s = 0; s < B; ++s) stuck[s] += w_acc[s] == 0.0 ? 1 : 0;
      if (controlled)
        for (std::size_t s = 0; s < B; ++s) speed_error[s] = std::max(speed_error[s], std::abs(v[top * B + s]));
    }
    if (step % 256 == 0)
      for (std::size_t s = 0; s < B; ++s)
        if (!std::isfinite(q[ba * B + s]) || !std::isfinite(v[bt * B + s]))
          return Status::error(StatusCode::diverged, "Monte Carlo: sample " + std::to_string(first_sample + s) +
                                                         " diverged by t = " + number(static_cast<double>(step) * dt) +
                                                         " s; reduce [solver] dt");
    record(step);
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t s = 0; s < B; ++s) {
    double* summary = out + s * values + 2 * records;
    summary[stuck_steps] = static_cast<double>(stuck[s]);
    summary[saturated_steps] = controlled ? static_cast<double>(saturation[s]) : nan;
    summary[top_speed_error_max] = controlled ? speed_error[s] : nan;
    summary[surface_torque_change] = controlled ? torque_change[s] : nan;
    double momentum = nan;
    if (controlled) {
      momentum = 0.0;
      for (std::size_t j = 0; j < n; ++j)
        momentum += torsional_momentum_[j] * (v[j * B + s] + (torsional_[j] != 0 ? omega_top : 0.0));
    }
    summary[angular_momentum_end] = momentum;
  }
  return Status::ok();
}

}  // namespace drillsim::at
