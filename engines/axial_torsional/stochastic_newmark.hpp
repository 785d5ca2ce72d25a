// Mean and covariance propagation of the stochastic Newmark scheme (seed eqs 5.35-5.44, Appendix C) for an
// equivalent linear system re-linearised every step (section 5.5.1):
//   E(Y_n+1) = A1 E(Y_n) + A2 H_n                                               (eq 5.44)
//   P_n+1    = A1 P_n A1^T + A3 A3^T,        P = R - E(Y) E(Y)^T                 (eq 5.42)
// Eq 5.42 is written for the correlation matrix R; subtracting the mean's outer product from both sides leaves
// the covariance recursion above, which is the same map without the cancellation that R suffers when the mean
// (metres of static stretch, radians of twist) dwarfs the spread (micrometres).
//
// A1 P A1^T is computed as two applications of the one-step map to the columns of P (P symmetric, so
// A1 P A1^T = A1 (A1 P)^T): band products and band solves only, never a dense 2n x 2n product. The noise enters
// at one DOF with intensity G = 2 pi S0 (Appendix A, not divided by dt), so A3 A3^T is a rank-two update:
// one direction for N (variance dt G) and one for P (variance dt^3 G / 12, the shared notes' reading of eq 5.34).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <drillsim/status.hpp>
#include <functional>
#include <vector>

#include "newmark_step.hpp"

namespace drillsim::at {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Gaussian state of Y = [q; v] (2n): mean and covariance.
struct GaussianState {
  Eigen::VectorXd mean;
  RowMatrix covariance;
};

/// What the linearisation gives for one step: K_eq = K + u e_c^T and the load F (constant over the step,
/// F_n = F_n+1 in eq 5.33: the offsets come from the previous step's moments, section 5.5.1).
struct EquivalentLinearSystem {
  StiffnessUpdate stiffness;
  DampingUpdate damping;
  Eigen::VectorXd load;  // n
};

using Lineariser = std::function<Status(const GaussianState& state, std::size_t step, EquivalentLinearSystem& out)>;
/// Called after step `step` (state at t = step dt); return a non-ok status to stop.
using Observer = std::function<Status(std::size_t step, const GaussianState& state)>;

struct ForceNoise {
  std::size_t dof = 0;
  double spectral_density = 0.0;  // S0 (two-sided), G = 2 pi S0
};

class StochasticNewmark {
 public:
  StochasticNewmark(NewmarkStep& step, ForceNoise noise) : step_(step), noise_(noise) {}

  /// Observes step 0 (the initial state), then advances `steps` steps. Fails with StatusCode::diverged naming
  /// the step if the covariance loses positivity or stops being finite.
  Status run(GaussianState& state, std::size_t steps, const Lineariser& linearise, const Observer& observe);

  /// One step from `state` with the given equivalent system (exposed for tests and benchmarks).
  Status advance(GaussianState& state, const EquivalentLinearSystem& system);

 private:
  NewmarkStep& step_;
  ForceNoise noise_;
  NewmarkStep::Workspace work_;
  RowMatrix scratch_;
  std::vector<double> impulse_, direction_n_, direction_p_, bridge_;
};

}  // namespace drillsim::at
