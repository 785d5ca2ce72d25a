// Stationary Gaussian closure (statistical linearisation) of any ModelSystem under white noise at its excitation
// DOF: the response is taken Gaussian, N(mean, P), and the nonlinear parts are replaced by their equivalent linear
// ones (Roberts & Spanos 1990, Random Vibration and Statistical Linearization, ch. 5; seed eqs 5.19-5.21):
//   second order  M y'' + (C + C_eq) y' + (K + K_eq) y = e xi,   K_eq = E[df/dq],  C_eq = E[df/dq'] + E[dh/dq']
//   first order   M y' + (C + C_eq) y = e xi,                   C_eq = E[df/dw] + E[dh/dw]
// with f the model's nonlinear force and h the friction contacts' force on the left-hand side,
// h = F_N r mu(|u|) sgn(u), u = q' - ground speed. For a Gaussian state E[dg/dz] = d E[g] / d mean, so the mean
// equations (K mean_q + E[f] + E[h] = b + mean_xi, resp. C mean_w + E[f] + E[h] = b + mean_xi) are solved by Newton
// steps with the same equivalent matrices, and the covariance by the Lyapunov equation A P + P A^T + Q = 0
// (drillsim/linear_response.hpp). Mean and covariance are iterated to a fixed point.
//
// Expectations: the model's force by product Gauss-Hermite quadrature over the state components it depends on
// (found from its Jacobian at probe points), exact for a polynomial force of degree < 2 order (the Duffing and Van
// der Pol terms); a contact's force, which jumps at u = 0, by Gauss-Legendre quadrature on each side of the jump over
// mean +- 10 sd of its speed, and its equivalent damping by Stein's identity E[h'] = E[(u - m) h] / s^2, which
// needs only values and includes the jump's delta term.
//
// A prescribed speed (the seed's driven top, eq 5.14): the driven DOF's angle Omega t and speed Omega are
// deterministic, so they leave the unknowns and their coupling -(C_FD Omega + K_FD Omega t) is a known load on the
// free DOFs, which enters the mean equation and not the covariance (seed eqs 5.42, 5.44: H_n). The angles grow as
// Omega t, so the stationary closure runs in coordinates relative to the rigid drift q = t w + y, w the free DOFs'
// mean rates u_F = -K_FF^-1 K_FD Omega_D and the driven ones' Omega_D: y is stationary when the model's force is
// invariant under q -> q + tau w and time (checked; refused otherwise, naming the transient mode). Its mean state
// is y's angles with w's rates; P is y's (the drift is deterministic), the driven rows zero. A bit-rock contact runs
// as its friction contact once its cutting torque is a constant load (stationary_reference.hpp:
// time_invariant_bit_rock, which the gaussian_closure solver calls).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"

namespace drillsim::model_mc {

struct ClosureOptions {
  double tolerance = 1e-12;          // relative change of mean and covariance between iterations
  std::size_t max_iterations = 500;  // Newton/fixed-point iterations
  std::size_t hermite_order = 20;    // Gauss-Hermite nodes per dimension of the model's force
  std::size_t legendre_order = 80;   // Gauss-Legendre nodes per side of a contact's jump
  std::size_t max_nodes = 200000;    // cap on the product rule's nodes (the order is lowered to fit)
};

struct ClosureResult {
  Eigen::VectorXd mean = {};        // state mean: (q, q') for second order (q' = the drift w, 0 undriven), w for first
  Eigen::MatrixXd covariance = {};  // state covariance, same layout
  Eigen::MatrixXd equivalent_stiffness = {}, equivalent_damping = {};  // K_eq, C_eq, n x n
  Eigen::VectorXd drift_rate = {};  // w: the rigid drift of a driven model (rad/s or m/s per DOF), 0 without a drive
  std::size_t iterations = 0;
  double change = 0.0;  // the last iteration's relative change
  bool converged = false;
  std::size_t force_dimensions = 0;        // state components the model's force depends on
  std::size_t hermite_order = 0;           // the order used (lowered if the product rule exceeded max_nodes)
  std::vector<std::string> warnings = {};  // where the closure is known to be poor
};

/// Refuses (invalid / not_provided, saying why) what the closure cannot run; `diverged` if the equivalent linear
/// system becomes unstable (no stationary Gaussian solution: a softening spring, too strong negative damping).
Status gaussian_closure(const ModelSystem& system, double spectral_density, double noise_mean,
                        const ClosureOptions& options, ClosureResult& out);

/// The transient closure's march: from N(start_mean, start_covariance) at t = 0 (the state layout of
/// ClosureResult), RK4 steps of `step`, the moments recorded after each count of steps in `record_steps`
/// (ascending).
struct TransientPlan {
  double step = 0.0;  // s
  std::vector<std::uint64_t> record_steps = {};
  Eigen::VectorXd start_mean = {};
  Eigen::MatrixXd start_covariance = {};
};

struct TransientMoments {
  double time = 0.0;                // s
  Eigen::VectorXd mean = {};        // state mean, layout of ClosureResult
  Eigen::MatrixXd covariance = {};  // state covariance
};

/// Transient Gaussian closure: the moment equations of the statistically linearised system marched in time,
///   mean' = E[F(z)],   P' = A_eq P + P A_eq^T + Q,   A_eq = E[dF/dz] under N(mean, P),
/// F the drift (M^-1 (b + mean_xi - C q' - K q - f) for the speeds; q' for the displacements), the expectations
/// by the same Gauss-Hermite rule as the stationary closure (exact for a polynomial force of degree < 2 order).
/// A linear model's equations are the exact moment equations (Lin & Cai 1995: the covariance equation of linear
/// random vibration). A driven DOF marches q_D' = Omega exactly; the start must give it that speed and no spread.
/// A contact at its ground speed without spread exerts sgn(0) mu(0) = 0 (as in monte_carlo); `diverged` on a
/// non-finite moment.
Status gaussian_closure_transient(const ModelSystem& system, double spectral_density, double noise_mean,
                                  const ClosureOptions& options, const TransientPlan& plan,
                                  std::vector<TransientMoments>& out);

/// Whether every friction contact of the system exerts no force: its law's coefficient is 0 at rest (static) and at
/// seven probe speeds from 0 to 1e3 (a frictionless law, e.g. coulomb with both coefficients 0), or F_N r = 0.
[[nodiscard]] bool frictionless(const ModelSystem& system);

/// The exact transient moments of a linear model (no nonlinear force, frictionless contacts) from the plan's start
/// at `times`: over the free state z_F' = A z_F + g0 + g1 t (g1 the ramp -M_FF^-1 K_FD Omega_D of the driven
/// angles), mean z_F(t) = Phi(t) (z_F(0) - alpha) + alpha + beta t with A beta = -g1, A alpha = beta - g0, and
/// P(t) = Phi P0 Phi^T + Qd(t), Phi = e^{A t}, Qd = int_0^t e^{A s} Q e^{A^T s} ds (Van Loan 1978); the driven
/// angles q_D(0) + Omega t. Layout of TransientMoments.
Status linear_transient_exact(const ModelSystem& system, double spectral_density, double noise_mean,
                              const TransientPlan& plan, const std::vector<double>& times,
                              std::vector<TransientMoments>& out);

}  // namespace drillsim::model_mc
