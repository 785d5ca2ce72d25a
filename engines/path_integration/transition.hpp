// Gaussian transition density of one path-integration step (seed eqs 4.27-4.29): its mean by RK4 and its
// covariance exactly (linear drift, Van Loan / eqs 4.30-4.32) or by the short-time Gaussian with the drift
// linearised along the mean path (nonlinear drift).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "system.hpp"

namespace drillsim::path_integration {

/// Mean and covariance of a 2-D Gaussian in (x, v).
struct Gaussian {
  double mean_x = 0.0, mean_v = 0.0;
  double var_x = 0.0, cov_xv = 0.0, var_v = 0.0;
};

/// Covariance of the transition of x' = v, v' = A_21 x + A_22 v + f(t) + sqrt(G) xi over tau from a
/// deterministic start: int_0^tau e^{A u} Q e^{A^T u} du with Q = diag(0, G), by Van Loan's block exponential.
Eigen::Matrix2d van_loan_covariance(const Eigen::Matrix2d& A, double G, double tau);

/// Seed eqs 4.30-4.34 for x'' + 2 xi wn x' + wn^2 x = W(t), E[W W] = G0 delta, zero start, 0 < xi < 1:
/// the transient covariance at time t.
Gaussian oscillator_covariance(double G0, double xi, double wn, double t);

/// Stationary covariance of the same oscillator: var_x = G0 / (4 xi wn^3), var_v = G0 / (4 xi wn), cov = 0.
Gaussian oscillator_stationary(double G0, double xi, double wn);

/// One RK4 transition map of a linear (affine) system: mean = M s + offset for a start s = (x, v), and the
/// covariance (the same for every start).
struct AffineStep {
  Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double tau = 0.0;
};

/// The constant Jacobian of a linear system, found by sampling (see detect_linearity).
struct LinearFit {
  bool linear = false;
  double k_x = 0.0, k_v = 0.0;
  double x_ref = 0.0, v_ref = 0.0;  // a point inside the sampled region, where the forcing f(t) is read
  double worst_mismatch = 0.0;      // largest relative deviation seen, for the error message
};

/// Samples the drift on a 7 x 7 lattice over [x_low, x_high] x [v_low, v_high] at times t0, (t0+t1)/2, t1 and
/// decides whether a = k_x x + k_v v + f(t) with constant k (relative tolerance 1e-10).
LinearFit detect_linearity(const System& system, double x_low, double x_high, double v_low, double v_high, double t0,
                           double t1);

/// RK4 (`substeps` equal sub-steps) of the fitted affine system a = k_x x + k_v v + f(t), with the forcing
/// f(t) = a(x_ref, v_ref, t) - k_x x_ref - k_v v_ref read from the drift inside the region where linearity was
/// verified (outside it a law may change, e.g. the friction's sign), applied to the origin and the unit starts:
/// the exact affine map of the RK4 scheme. The covariance is Van Loan's with the fitted Jacobian.
AffineStep linear_step(const System& system, const LinearFit& fit, double t, double tau, std::size_t substeps);

/// Mean by RK4 and covariance by the Lyapunov equation S' = A S + S A^T + Q with A the drift's Jacobian on the
/// RK4 stages (the short-time Gaussian with linearised drift), for a block of starts at time t.
/// out[k] receives the transition Gaussian of start (x[k], v[k]).
void linearised_step(const System& system, std::size_t count, const double* x, const double* v, double t, double tau,
                     std::size_t substeps, Gaussian* out);

/// Deterministic RK4 of the drift alone (no noise), for a block of starts: mean only.
void rk4_mean(const System& system, std::size_t count, double* x, double* v, double t, double tau,
              std::size_t substeps);

}  // namespace drillsim::path_integration
