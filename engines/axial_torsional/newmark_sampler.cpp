#include "newmark_sampler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "right_side_sweep.hpp"

namespace drillsim::at {

namespace {

constexpr double two_pi = 6.283185307179586476925286766559;

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// The sampler's passes over the whole block (n DOFs x B samples, structure of arrays), cloned per instruction set.
// The clones do the same operations in the same order (this file is compiled with -ffp-contract=off, since
// AVX-512F has FMA), so every clone gives the same bits, and the same bits as the loops written inline before.

/// The terms of eq 5.33's right side beyond the two band products, per sample (SoA) where they vary.
struct RowTerms {
  const double* load = nullptr;  // F0 (n)
  double dt = 0.0, half = 0.0;
  const double* bridge_force = nullptr;   // (C + dt/2 K) b (n), or null without the bridge term
  const double* bridge_normal = nullptr;  // P (B)
  std::size_t noise_dof = 0, axial = 0, torsional = 0, top = 0;
  const double* noise = nullptr;  // w (B): dt w at the noise DOF
  const double* wob = nullptr;    // the previous step's bit forces (B): -dt/2 WOB, -dt/2 TOB
  const double* tob = nullptr;
  const double* motor_torque = nullptr;  // (B), or null without a controlled top: dt T_m at the top
};

/// r = -dt [C v + K (q + dt/2 v)] + dt F0 (- c P) + dt w e_noise - dt/2 (WOB e_a + TOB e_t) (+ dt T_m e_top), then
/// the forward sweep of the E0 solve, in one pass over the DOFs (right_side_sweep.hpp). Each value sees the
/// operations of the former passes (mid-step, products, loads, the per-sample rows) in their order.
[[gnu::target_clones("avx512f", "avx2", "default")]] void right_side_forward(
    const banded::BandMatrix& damping, const banded::BandMatrix& stiffness, const banded::SymmetricBandFactor& factor,
    const double* q, const double* v, const RowTerms& terms, double* r, std::size_t count) noexcept {
  // Local copies: through `terms` every row write could alias the pointers, and the loops would not vectorise.
  const double dt = terms.dt, half = terms.half;
  const double* __restrict load = terms.load;
  const double* __restrict bridge_force = terms.bridge_force;
  const double* __restrict bridge_normal = terms.bridge_normal;
  const double* __restrict noise = terms.noise;
  const double* __restrict wob = terms.wob;
  const double* __restrict tob = terms.tob;
  const double* __restrict motor_torque = terms.motor_torque;
  const std::size_t noise_dof = terms.noise_dof, axial = terms.axial, torsional = terms.torsional, top = terms.top;
  detail::right_side_forward(
      damping, stiffness, factor, q, v, half, r,
      count, [&](std::size_t i, double* __restrict row) __attribute__((always_inline)) {
        const double f = dt * load[i];
        for (std::size_t s = 0; s < count; ++s) row[s] += f;
        if (bridge_force != nullptr && bridge_force[i] != 0.0) {
          const double c = bridge_force[i];
          for (std::size_t s = 0; s < count; ++s) row[s] -= c * bridge_normal[s];
        }
        if (i == noise_dof)
          for (std::size_t s = 0; s < count; ++s) row[s] += dt * noise[s];
        if (i == axial)
          for (std::size_t s = 0; s < count; ++s) row[s] -= half * wob[s];
        if (i == torsional)
          for (std::size_t s = 0; s < count; ++s) row[s] -= half * tob[s];
        if (motor_torque != nullptr && i == top)
          for (std::size_t s = 0; s < count; ++s) row[s] += dt * motor_torque[s];
      });
}

/// The predictor without the new bit forces, q += dt/2 (2 v + r) + b_i P and v += r (b null: no bridge term),
/// followed in the same pass by the corrector, the end-of-step bit forces through the fixed E0^-1 columns g_a, g_t:
/// v -= dt/2 (g_a W + g_t T), q -= dt^2/4 (g_a W + g_t T). Each value sees the same operations in the same order as
/// two separate passes would give it, with one pass over q and v instead of two.
[[gnu::target_clones("avx512f", "avx2", "default")]] void predict_and_correct(
    double* __restrict q, double* __restrict v, const double* __restrict r, const double* bridge,
    const double* __restrict bridge_normal, const double* g_axial, const double* g_torsional,
    const double* __restrict wob, const double* __restrict tob, double half, double quarter, std::size_t n,
    std::size_t count) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    double* __restrict qi = q + i * count;
    double* __restrict vi = v + i * count;
    const double* __restrict ri = r + i * count;
    const double bi = bridge != nullptr ? bridge[i] : 0.0;
    const double ga = g_axial[i], gt = g_torsional[i];
    if (ga == 0.0 && gt == 0.0) {
      for (std::size_t s = 0; s < count; ++s) {
        qi[s] += half * (2.0 * vi[s] + ri[s]) + bi * bridge_normal[s];
        vi[s] += ri[s];
      }
      continue;
    }
    for (std::size_t s = 0; s < count; ++s) {
      double position = qi[s], rate = vi[s];
      position += half * (2.0 * rate + ri[s]) + bi * bridge_normal[s];
      rate += ri[s];
      const double response = ga * wob[s] + gt * tob[s];
      rate -= half * response;
      position -= quarter * response;
      qi[s] = position;
      vi[s] = rate;
    }
  }
}

}  // namespace

NewmarkSampler::NewmarkSampler(const BitSystem& system, const NewmarkStep& step, const StaticState& initial,
                               SamplerSettings settings)
    : system_(system), step_(step), initial_(initial), settings_(std::move(settings)) {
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
  std::vector<double> d_pred(B), w_pred(B), d_try(B), w_try(B), d_acc(B), w_acc(B), r1(B), r2(B), norm(B), dir_d(B),
      dir_w(B), lambda(B), W(B), T(B), Wd(B), Td(B), Tw(B), speed(B);
  std::vector<unsigned char> state(B);  // 0: first evaluation, 1: searching, 2: converged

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
  RowTerms terms;
  terms.load = F0;
  terms.dt = dt, terms.half = half;
  terms.bridge_force = bridged ? bridge_force_.data() : nullptr;
  terms.bridge_normal = bridge_normal.data();
  terms.noise_dof = settings_.noise_dof, terms.axial = ba, terms.torsional = bt, terms.top = top;
  terms.noise = noise.data(), terms.wob = wob.data(), terms.tob = tob.data();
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
    right_side_forward(step_.damping_impulse(), step_.stiffness_impulse(), step_.effective_mass(), q.data(), v.data(),
                       terms, r.data(), B);
    step_.effective_mass().backward(r.data(), B);
    // Predictor without the new bit forces, v* = v + r, q* = q + dt/2 (v + v*) + b P: at the bit's two DOFs here
    // (the same expressions as predict_and_correct), at every DOF with the corrector after the bit solve.
    const double bridge_axial = bridged ? bridge_[ba] : 0.0;
    // Implicit bit state: start from the predictor corrected with the previous step's forces.
    for (std::size_t s = 0; s < B; ++s) {
      d_pred[s] = q[ba * B + s] + (half * (2.0 * v[ba * B + s] + r[ba * B + s]) + bridge_axial * bridge_normal[s]);
      w_pred[s] = omega_top + (v[bt * B + s] + r[bt * B + s]);
      d_try[s] = d_pred[s] - a_aa_ * wob[s] - a_at_ * tob[s];
      w_try[s] = w_pred[s] - b_ta_ * wob[s] - b_tt_ * tob[s];
      state[s] = 0;
      lambda[s] = 1.0;
    }
    bool all_done = false;
    for (std::size_t iteration = 0; iteration < settings_.max_newton_iterations && !all_done; ++iteration) {
      for (std::size_t s = 0; s < B; ++s) speed[s] = w_try[s] > 0.0 ? w_try[s] : 0.0;  // +0.0: slip torque at rest
      DRILLSIM_TRY(system_.law->evaluate(law));
      all_done = true;
      for (std::size_t s = 0; s < B; ++s) {
        if (state[s] == 2) continue;
        const double R1 = d_try[s] - d_pred[s] + a_aa_ * W[s] + a_at_ * T[s];
        const double R2 = w_try[s] - w_pred[s] + b_ta_ * W[s] + b_tt_ * T[s];
        // Residual norm in units of 1 nm and 1 micro-rad/s, the scales the tolerances below resolve.
        const double size = std::hypot(R1 * 1e9, R2 * 1e6);
        if (state[s] == 0 || size <= (1.0 - 1e-4 * lambda[s]) * norm[s]) {
          d_acc[s] = d_try[s], w_acc[s] = w_try[s], norm[s] = size;
          wob[s] = W[s], tob[s] = T[s];
          if (std::abs(R1) <= 1e-14 + 1e-12 * std::abs(d_try[s]) &&
              std::abs(R2) <= 1e-11 + 1e-12 * std::abs(w_try[s])) {
            state[s] = 2;
            continue;
          }
          const double slope_w = w_try[s] > 0.0 ? Tw[s] : 0.0;  // the slip torque is held constant below 0
          const double j11 = 1.0 + a_aa_ * Wd[s] + a_at_ * Td[s], j12 = a_at_ * slope_w;
          const double j21 = b_ta_ * Wd[s] + b_tt_ * Td[s], j22 = 1.0 + b_tt_ * slope_w;
          const double det = j11 * j22 - j12 * j21;
          dir_d[s] = -(j22 * R1 - j12 * R2) / det;
          dir_w[s] = -(j11 * R2 - j21 * R1) / det;
          lambda[s] = 1.0;
          state[s] = 1;
        } else {
          lambda[s] *= 0.5;
          if (lambda[s] < 1e-12)
            return Status::error(StatusCode::not_converged,
                                 "Monte Carlo: the implicit bit-rock solve found no descent at t = " +
                                     number(static_cast<double>(step) * dt) + " s (sample " +
                                     std::to_string(first_sample + s) + "); reduce [solver] dt");
        }
        d_try[s] = d_acc[s] + lambda[s] * dir_d[s];
        w_try[s] = w_acc[s] + lambda[s] * dir_w[s];
        all_done = false;
      }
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
    predict_and_correct(q.data(), v.data(), r.data(), bridged ? bridge_.data() : nullptr, bridge_normal.data(),
                        g_axial_.data(), g_torsional_.data(), wob.data(), tob.data(), half, quarter, n, B);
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
