// Exact discrete-time map of the Kanai-Tajimi ground filter over one step.
//
// Filter: x'' + 2 zeta w x' + w^2 x = -n(t), n white noise with E[n(t) n(t+s)] = G delta(s), G = 2 pi S0.
// In state form s = (x, v): ds = A s dt + b dW, A = [[0, 1], [-w^2, -2 zeta w]], b = (0, -sqrt(G)).
// Over a step h the state moves exactly as s_{k+1} = Phi s_k + e_k with
//   Phi = exp(A h),   e_k ~ N(0, Q),   Q = integral_0^h exp(A t) b b^T exp(A^T t) dt,
// the blocks of Van Loan's matrix exponential. They are computed here in the balanced coordinates
// (w x, v), where A h = theta N with theta = w h and N = [[0, 1], [-1, -2 zeta]], so everything depends on
// (theta, zeta) alone and no entry is inflated by w^2. Method: Taylor series of exp(theta N) and of the
// covariance integral on theta / 2^s (with |N| theta / 2^s <= 1/2, 24 terms: truncation below 1e-25), then s
// doublings Phi(2h) = Phi(h)^2, Q(2h) = Q(h) + Phi(h) Q(h) Phi(h)^T. Each doubling adds positive
// semi-definite matrices, so the small entry Q_xx ~ G h^3 / 3 keeps its relative precision at tiny steps,
// where the shortcut Q = P - Phi P Phi^T would cancel catastrophically (relative error ~ eps / (zeta theta^3)).
// Valid for every zeta > 0 (under-, critically and over-damped) and every h > 0.
#pragma once

#include <cmath>

namespace drillsim::random_inputs {

struct Matrix2 {
  double xx = 0.0, xv = 0.0, vx = 0.0, vv = 0.0;
};

inline Matrix2 operator*(const Matrix2& l, const Matrix2& r) noexcept {
  return {l.xx * r.xx + l.xv * r.vx, l.xx * r.xv + l.xv * r.vv, l.vx * r.xx + l.vv * r.vx, l.vx * r.xv + l.vv * r.vv};
}
inline Matrix2 transpose(const Matrix2& m) noexcept { return {m.xx, m.vx, m.xv, m.vv}; }

/// Phi and Q of one step in physical coordinates (x, v), plus the lower Cholesky factor of Q.
struct FilterStep {
  Matrix2 transition;
  Matrix2 covariance;
  Matrix2 covariance_factor;  // L with L L^T = Q (L.xv = 0)
};

/// Stationary covariance P (solution of A P + P A^T + b b^T = 0): diagonal, P_xx = pi S0 / (2 zeta w^3),
/// P_vv = pi S0 / (2 zeta w), written here with G = 2 pi S0.
inline Matrix2 filter_stationary_covariance(double omega, double zeta, double intensity) noexcept {
  return {intensity / (4.0 * zeta * omega * omega * omega), 0.0, 0.0, intensity / (4.0 * zeta * omega)};
}

/// Exact one-step map for natural frequency omega (rad/s), damping ratio zeta (> 0), white-noise intensity
/// G = 2 pi S0, and step h (s).
inline FilterStep discretise_filter(double omega, double zeta, double intensity, double h) noexcept {
  const double theta = omega * h;
  const Matrix2 n{0.0, 1.0, -1.0, -2.0 * zeta};
  const double norm = 1.0 + 2.0 * zeta;  // 1-norm of N
  int doublings = 0;
  double theta0 = theta;
  while (norm * theta0 > 0.5 && doublings < 1100) {
    theta0 *= 0.5;
    ++doublings;
  }
  // exp(theta0 N) = sum U_k, U_{k+1} = theta0 N U_k / (k + 1).
  // Covariance integral: F(t) = exp(N t) E exp(N^T t), E = e_v e_v^T, has F' = N F + F N^T, so with terms
  // T_k = F_k theta0^k: T_0 = E, T_{k+1} = theta0 (N T_k + T_k N^T) / (k + 1), and Qhat = theta0 sum T_k / (k+1).
  Matrix2 phi{1.0, 0.0, 0.0, 1.0}, u{1.0, 0.0, 0.0, 1.0};
  Matrix2 t{0.0, 0.0, 0.0, 1.0}, q{0.0, 0.0, 0.0, theta0};
  for (int k = 0; k < 24; ++k) {
    const double f = theta0 / (k + 1);
    u = n * u;
    u = {u.xx * f, u.xv * f, u.vx * f, u.vv * f};
    phi = {phi.xx + u.xx, phi.xv + u.xv, phi.vx + u.vx, phi.vv + u.vv};
    const Matrix2 nt = n * t;
    const Matrix2 tn = t * transpose(n);
    t = {(nt.xx + tn.xx) * f, (nt.xv + tn.xv) * f, (nt.vx + tn.vx) * f, (nt.vv + tn.vv) * f};
    const double g = theta0 / (k + 2);
    q = {q.xx + t.xx * g, q.xv + t.xv * g, q.vx + t.vx * g, q.vv + t.vv * g};
  }
  for (int i = 0; i < doublings; ++i) {
    const Matrix2 spread = phi * q * transpose(phi);
    q = {q.xx + spread.xx, q.xv + spread.xv, q.vx + spread.vx, q.vv + spread.vv};
    q.xv = q.vx = 0.5 * (q.xv + q.vx);
    phi = phi * phi;
  }
  // Back to (x, v): x = (w x) / w. Q in balanced coordinates carries the factor G / w (time scaled by w).
  const double scale = intensity / omega;
  FilterStep step;
  step.transition = {phi.xx, phi.xv / omega, phi.vx * omega, phi.vv};
  step.covariance = {scale * q.xx / (omega * omega), scale * q.xv / omega, scale * q.vx / omega, scale * q.vv};
  // Cholesky of the dimensionless Qhat (well scaled), then scaled back the same way.
  const double l_xx = std::sqrt(q.xx);
  const double l_vx = l_xx > 0.0 ? q.vx / l_xx : 0.0;
  const double l_vv = std::sqrt(std::fmax(0.0, q.vv - l_vx * l_vx));
  const double root = std::sqrt(scale);
  step.covariance_factor = {root * l_xx / omega, 0.0, root * l_vx, root * l_vv};
  return step;
}

}  // namespace drillsim::random_inputs
