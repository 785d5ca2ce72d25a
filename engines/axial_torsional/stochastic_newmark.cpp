#include "stochastic_newmark.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace drillsim::at {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;

/// P += a a^T + b b^T (m x m, row-major): the two unit noises' responses (cloned per instruction set; this file is
/// compiled without contraction, so every clone gives the same bits).
[[gnu::target_clones("avx512f", "avx2", "default")]] void rank_two_update(double* P, const double* __restrict a,
                                                                          const double* __restrict b,
                                                                          std::size_t m) noexcept {
  for (std::size_t i = 0; i < m; ++i) {
    double* __restrict row = P + i * m;
    const double ai = a[i], bi = b[i];
    for (std::size_t j = 0; j < m; ++j) row[j] += ai * a[j] + bi * b[j];
  }
}

/// P_ij = P_ji = (P_ij + P_ji) / 2 for i < j, in square tiles so that the column reads stay in L1 (each pair is
/// averaged once, the same arithmetic as an untiled loop).
void symmetrise(double* P, std::size_t m) noexcept {
  constexpr std::size_t tile = 16;
  for (std::size_t i0 = 0; i0 < m; i0 += tile)
    for (std::size_t j0 = i0; j0 < m; j0 += tile)
      for (std::size_t i = i0; i < std::min(m, i0 + tile); ++i)
        for (std::size_t j = std::max(j0, i + 1); j < std::min(m, j0 + tile); ++j) {
          const double s = 0.5 * (P[i * m + j] + P[j * m + i]);
          P[i * m + j] = s;
          P[j * m + i] = s;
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
  step_.advance(P.data(), P.data() + n * m, m, nullptr, nullptr, work_);  // P <- A1 P
  scratch_ = P.transpose();                                               // (A1 P)^T = P A1^T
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
    rank_two_update(P.data(), direction_n_.data(), direction_p_.data(), m);
  }
  // Rounding makes the two triangles drift apart by ~1e-16 relative per step; keep P exactly symmetric.
  symmetrise(P.data(), m);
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
