#include "stochastic_newmark.hpp"

#include <algorithm>
#include <cmath>
#include <drillsim/random_block.hpp>
#include <string>

namespace drillsim::at {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;

#define DRILLSIM_ISA_KERNELS "stochastic_newmark_kernels.inc"
#include <drillsim/isa_copies.inc>

void add_noise_and_symmetrise(double* P, const double* a, const double* b, std::size_t m) noexcept {
  DRILLSIM_ISA_DISPATCH(add_noise_and_symmetrise, P, a, b, m);
}

}  // namespace

Status StochasticNewmark::advance(GaussianState& state, const EquivalentLinearSystem& system) {
  const std::size_t n = step_.size(), m = 2 * n;
  const double dt = step_.dt();
  if (!step_.set_update(system.stiffness, system.damping))
    return Status::error(StatusCode::diverged, "stochastic Newmark: the equivalent effective mass is singular");

  // Mean (eq 5.44): the load is constant over the step, so dt/2 (F_n + F_n+1) = dt F.
  impulse_.resize(n);
  for (std::size_t i = 0; i < n; ++i) impulse_[i] = dt * system.load(static_cast<Eigen::Index>(i));
  step_.advance(state.mean.data(), state.mean.data() + n, 1, impulse_.data(), nullptr, work_);

  // A1 P A1^T: the columns of P are states; P is row-major, so rows 0..n-1 are the q block, n..2n-1 the v block.
  RowMatrix& P = state.covariance;
  scratch_.resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  step_.advance_transposed(P.data(), P.data() + n * m, m, scratch_.data(), work_);  // (A1 P)^T = P A1^T
  step_.advance(scratch_.data(), scratch_.data() + n * m, m, nullptr, nullptr, work_);
  P.swap(scratch_);  // the same values as a copy, without moving 2n x 2n doubles

  // A3 A3^T: the responses to the two unit noises N and P of eqs 5.33, 5.34 (independent, unit variance).
  const double G = two_pi * noise_.spectral_density;
  if (G > 0.0) {
    direction_n_.assign(m, 0.0);
    direction_p_.assign(m, 0.0);
    bridge_.assign(n, 0.0);
    // N: impulse sqrt(dt G) at the noise DOF, from rest.
    std::vector<double> impulse(n, 0.0);
    impulse[noise_.dof] = std::sqrt(dt * G);
    step_.advance(direction_n_.data(), direction_n_.data() + n, 1, impulse.data(), nullptr, work_);
    // P: displacement M^-1 B dt sqrt(dt) / sqrt(12) (the shared notes: variance dt^3 G / 12).
    bridge_[noise_.dof] = std::sqrt(G) * dt * std::sqrt(dt) / std::sqrt(12.0);
    step_.mass_factor().solve(bridge_.data(), 1);
    step_.advance(direction_p_.data(), direction_p_.data() + n, 1, nullptr, bridge_.data(), work_);
  }
  add_noise_and_symmetrise(P.data(), G > 0.0 ? direction_n_.data() : nullptr, G > 0.0 ? direction_p_.data() : nullptr,
                           m);
  return Status::ok();
}

Status StochasticNewmark::run(GaussianState& state, std::size_t steps, const Lineariser& linearise,
                              const Observer& observe) {
  const std::size_t m = 2 * step_.size();
  if (static_cast<std::size_t>(state.mean.size()) != m || static_cast<std::size_t>(state.covariance.rows()) != m ||
      static_cast<std::size_t>(state.covariance.cols()) != m)
    return Status::invalid("stochastic Newmark: the state does not match the model's size");
  DRILLSIM_TRY(observe(0, state));
  EquivalentLinearSystem system;
  for (std::size_t step = 1; step <= steps; ++step) {
    DRILLSIM_TRY(linearise(state, step - 1, system));
    DRILLSIM_TRY(advance(state, system));
    bool healthy = state.mean.allFinite();
    for (std::size_t i = 0; i < m && healthy; ++i) {
      const double d = state.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      healthy = std::isfinite(d) && d >= -1e-12 * (1.0 + std::abs(d));
    }
    if (!healthy)
      return Status::error(StatusCode::diverged, "stochastic Newmark diverged at step " + std::to_string(step) +
                                                     " (t = " + std::to_string(static_cast<double>(step) * step_.dt()) +
                                                     " s): reduce [solver] dt");
    DRILLSIM_TRY(observe(step, state));
  }
  return Status::ok();
}

}  // namespace drillsim::at
