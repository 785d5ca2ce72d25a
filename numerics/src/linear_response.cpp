#include "drillsim/linear_response.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <complex>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace drillsim::linear {

Eigen::MatrixXd state_matrix(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& damping,
                             const Eigen::MatrixXd& stiffness) {
  const Eigen::Index n = mass.rows();
  const Eigen::LDLT<Eigen::MatrixXd> m(mass);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -m.solve(stiffness);
  A.bottomRightCorner(n, n) = -m.solve(damping);
  return A;
}

Eigen::MatrixXd force_noise_intensity(const Eigen::MatrixXd& mass, Eigen::Index dof, double S0) {
  const Eigen::Index n = mass.rows();
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
  unit(dof) = 1.0;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  b.tail(n) = Eigen::LDLT<Eigen::MatrixXd>(mass).solve(unit);
  constexpr double two_pi = 6.283185307179586476925286766559;
  return two_pi * S0 * b * b.transpose();
}

Eigen::MatrixXd stationary_covariance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  // With A = V L V^-1: (V^-1 P V^-H)_ij = -(V^-1 Q V^-H)_ij / (l_i + conj(l_j)).
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(A);
  if (eigen.info() != Eigen::Success) throw std::runtime_error("stationary_covariance: eigen-decomposition failed");
  const Eigen::VectorXcd lambda = eigen.eigenvalues();
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (lambda(i).real() >= 0.0)
      throw std::runtime_error(
          "stationary_covariance: the system is not asymptotically stable (an eigenvalue has "
          "non-negative real part), so no stationary state exists");
  const Eigen::MatrixXcd V = eigen.eigenvectors();
  const Eigen::MatrixXcd Vinv = V.inverse();
  Eigen::MatrixXcd Qt = Vinv * Q.cast<std::complex<double>>() * Vinv.adjoint();
  for (Eigen::Index i = 0; i < Qt.rows(); ++i)
    for (Eigen::Index j = 0; j < Qt.cols(); ++j) Qt(i, j) /= -(lambda(i) + std::conj(lambda(j)));
  const Eigen::MatrixXd P = (V * Qt * V.adjoint()).real();
  return 0.5 * (P + P.transpose());
}

DiscreteMap discrete_covariance_map(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, double dt) {
  // Van Loan: exp([[-A, Q], [0, A^T]] dt) = [[., G], [0, F]] with Phi = F^T and Qd = Phi G.
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  block.topLeftCorner(n, n) = -A * dt;
  block.topRightCorner(n, n) = Q * dt;
  block.bottomRightCorner(n, n) = A.transpose() * dt;
  const Eigen::MatrixXd E = block.exp();
  DiscreteMap map;
  map.transition = E.bottomRightCorner(n, n).transpose();
  const Eigen::MatrixXd Qd = map.transition * E.topRightCorner(n, n);
  map.noise_covariance = 0.5 * (Qd + Qd.transpose());
  return map;
}

}  // namespace drillsim::linear
