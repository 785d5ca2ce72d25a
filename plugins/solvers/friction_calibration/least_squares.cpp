#include "least_squares.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <string>

namespace drillsim::friction_calibration {
namespace {

double sum_of_squares(const std::vector<double>& observed, const std::vector<double>& predicted) {
  double rss = 0.0;
  for (std::size_t j = 0; j < observed.size(); ++j) rss += (observed[j] - predicted[j]) * (observed[j] - predicted[j]);
  return rss;
}

Status jacobian(const Model& model, const std::vector<double>& theta, double step, std::size_t n, Eigen::MatrixXd& j) {
  const std::size_t p = theta.size();
  j.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
  std::vector<double> up, down;
  for (std::size_t k = 0; k < p; ++k) {
    std::vector<double> a = theta, b = theta;
    a[k] += step;
    b[k] -= step;  // the model accepts a slightly negative friction: only the estimate is bounded
    DRILLSIM_TRY(model(a, up));
    DRILLSIM_TRY(model(b, down));
    for (std::size_t r = 0; r < n; ++r)
      j(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = (up[r] - down[r]) / (2.0 * step);
  }
  return Status::ok();
}

}  // namespace

Status fit_least_squares(const Model& model, const std::vector<double>& observed, std::vector<double> start,
                         double lower, double confidence, double step, LeastSquaresFit& fit) {
  const std::size_t n = observed.size(), p = start.size();
  if (n <= p)
    return Status::invalid("least squares: " + std::to_string(n) + " observations for " + std::to_string(p) +
                           " parameters; need more observations than parameters");
  std::vector<double> theta = std::move(start), predicted;
  DRILLSIM_TRY(model(theta, predicted));
  double rss = sum_of_squares(observed, predicted);
  double damping = 0.0;
  Eigen::MatrixXd j;
  fit = LeastSquaresFit{};
  for (fit.iterations = 1; fit.iterations <= 100; ++fit.iterations) {
    DRILLSIM_TRY(jacobian(model, theta, step, n, j));
    Eigen::VectorXd r(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) r(static_cast<Eigen::Index>(k)) = observed[k] - predicted[k];
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd jtr = j.transpose() * r;
    bool improved = false;
    double change = 0.0;
    for (int attempt = 0; attempt < 30 && !improved; ++attempt) {
      Eigen::MatrixXd a = jtj;
      for (Eigen::Index k = 0; k < a.rows(); ++k) a(k, k) *= 1.0 + damping;
      const Eigen::VectorXd delta = a.ldlt().solve(jtr);
      std::vector<double> next = theta;
      for (std::size_t k = 0; k < p; ++k) next[k] = std::max(lower, theta[k] + delta(static_cast<Eigen::Index>(k)));
      std::vector<double> next_predicted;
      DRILLSIM_TRY(model(next, next_predicted));
      const double next_rss = sum_of_squares(observed, next_predicted);
      if (next_rss <= rss) {
        change = 0.0;
        for (std::size_t k = 0; k < p; ++k) change = std::max(change, std::fabs(next[k] - theta[k]));
        theta = next;
        predicted = std::move(next_predicted);
        rss = next_rss;
        improved = true;
        damping *= 0.1;
      } else {
        damping = damping == 0.0 ? 1e-3 : 10.0 * damping;
      }
    }
    if (!improved || change < 1e-12) {
      fit.converged = true;
      break;
    }
  }
  DRILLSIM_TRY(jacobian(model, theta, step, n, j));
  const Eigen::MatrixXd jtj = j.transpose() * j;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  if (!lu.isInvertible())
    return Status::invalid(
        "least squares: the data do not determine every parameter (J^T J is singular): e.g. no field data "
        "below the casing shoe, or none above it and no cased-hole friction to hold");
  const double dof = static_cast<double>(n - p);
  fit.residual_std = std::sqrt(rss / dof);
  const Eigen::MatrixXd covariance = fit.residual_std * fit.residual_std * lu.inverse();
  fit.t_quantile = boost::math::quantile(boost::math::students_t(dof), 0.5 * (1.0 + confidence));
  fit.estimate = theta;
  for (std::size_t k = 0; k < p; ++k) {
    const double se = std::sqrt(covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)));
    fit.standard_error.push_back(se);
    fit.low.push_back(theta[k] - fit.t_quantile * se);
    fit.high.push_back(theta[k] + fit.t_quantile * se);
  }
  for (Eigen::Index a = 0; a < covariance.rows(); ++a)
    for (Eigen::Index b = 0; b < covariance.cols(); ++b) fit.covariance.push_back(covariance(a, b));
  return Status::ok();
}

}  // namespace drillsim::friction_calibration
