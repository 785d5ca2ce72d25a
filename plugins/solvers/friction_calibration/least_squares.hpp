// Nonlinear least squares by Gauss-Newton (Levenberg-damped when a step does not lower the residual), with
// Wald confidence intervals from the Jacobian's covariance s^2 (J^T J)^-1.
#pragma once

#include <drillsim/status.hpp>
#include <functional>
#include <vector>

namespace drillsim::friction_calibration {

/// model(theta, out): the model's prediction of every observation at parameters theta.
using Model = std::function<Status(const std::vector<double>& theta, std::vector<double>& prediction)>;

struct LeastSquaresFit {
  std::vector<double> estimate;
  std::vector<double> standard_error;
  std::vector<double> low, high;   // confidence interval, estimate -+ t_{n-p, (1+c)/2} standard_error
  std::vector<double> covariance;  // p x p, row-major, s^2 (J^T J)^-1
  double residual_std = 0.0;       // s = sqrt(RSS / (n - p))
  double t_quantile = 0.0;
  std::size_t iterations = 0;
  bool converged = false;
};

/// Fits `theta` (starting at `start`, kept >= `lower`) to `observed`. The Jacobian is a central difference
/// with step `step` per parameter. Needs n > p observations; errors name what failed.
Status fit_least_squares(const Model& model, const std::vector<double>& observed, std::vector<double> start,
                         double lower, double confidence, double step, LeastSquaresFit& fit);

}  // namespace drillsim::friction_calibration
