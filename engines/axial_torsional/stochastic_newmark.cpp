#include "stochastic_newmark.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace drillsim::at {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;

/// Rounding makes the two triangles of A1 P A1^T drift apart by ~1e-16 relative per step, so P is kept exactly
/// symmetric: P_ij = P_ji = ((P_ij + u_ij) + (P_ji + u_ij)) / 2 with u = a a^T + b b^T the two unit noises'
/// responses (a, b null: u = 0), in one pass of 16 x 16 tile pairs so that the column reads stay in L1. Each value
/// sees the operations of the former separate passes (P += a a^T + b b^T row by row, then the average: a_j a_i is
/// a_i a_j exactly). Cloned per instruction set; this file is compiled without contraction, so every clone gives
/// the same bits.
[[gnu::target_clones("avx512f", "avx2", "default")]] void add_noise_and_symmetrise(double* P, const double* a,
                                                                                   const double* b,
                                                                                   std::size_t m) noexcept {
  constexpr std::size_t tile = 16;
  const bool noise = a != nullptr;
  for (std::size_t i0 = 0; i0 < m; i0 += tile)
    for (std::size_t j0 = i0; j0 < m; j0 += tile)
      for (std::size_t i = i0; i < std::min(m, i0 + tile); ++i) {
        double* __restrict row = P + i * m;
        if (noise && j0 == i0) row[i] += a[i] * a[i] + b[i] * b[i];
        for (std::size_t j = std::max(j0, i + 1); j < std::min(m, j0 + tile); ++j) {
          const double u = noise ? a[i] * a[j] + b[i] * b[j] : 0.0;
          const double upper = noise ? row[j] + u : row[j], lower = noise ? P[j * m + i] + u : P[j * m + i];
          const double average = 0.5 * (upper + lower);
          row[j] = average;
          P[j * m + i] = average;
        }
      }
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
