// Exact second moments of linear systems under white noise: the references every stochastic solver is
// checked against (shared notes, "exact results").
//
// State-space form z' = A z + b w(t), w white noise of two-sided density S0, so Q = 2 pi S0 b b^T.
#pragma once

#include <Eigen/Core>

namespace drillsim::linear {

/// A = [[0, I], [-M^-1 K, -M^-1 C]] for M u'' + C u' + K u = f; size 2n.
Eigen::MatrixXd state_matrix(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& damping,
                             const Eigen::MatrixXd& stiffness);

/// Q = 2 pi S0 b b^T for a unit force of density S0 at DOF `dof`: b = [0; M^-1 e_dof].
Eigen::MatrixXd force_noise_intensity(const Eigen::MatrixXd& mass, Eigen::Index dof, double S0);

/// Stationary covariance: solves A P + P A^T + Q = 0 by eigen-decomposition (A diagonalisable, stable).
Eigen::MatrixXd stationary_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// Exact one-step map over dt (Van Loan 1978): P(t + dt) = Phi P(t) Phi^T + Qd.
struct DiscreteMap {
  Eigen::MatrixXd transition;        // Phi = exp(A dt)
  Eigen::MatrixXd noise_covariance;  // Qd = int_0^dt exp(A s) Q exp(A^T s) ds
};
DiscreteMap discrete_covariance_map(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, double dt);

}  // namespace drillsim::linear
