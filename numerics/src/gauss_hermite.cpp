#include "drillsim/gauss_hermite.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

namespace drillsim::quadrature {

GaussHermiteRule gauss_hermite(std::size_t order) {
  if (order < 1 || order > 200)
    throw std::invalid_argument("gauss_hermite: order = " + std::to_string(order) + " (rule: 1 <= order <= 200)");
  const auto n = static_cast<Eigen::Index>(order);
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n), off(n > 1 ? n - 1 : 0);
  for (Eigen::Index k = 1; k < n; ++k) off(k - 1) = std::sqrt(static_cast<double>(k));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  eigen.computeFromTridiagonal(diagonal, off, Eigen::ComputeEigenvectors);
  GaussHermiteRule rule;
  rule.nodes.resize(order);
  rule.weights.resize(order);
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    rule.nodes[static_cast<std::size_t>(i)] = eigen.eigenvalues()(i);
    const double v = eigen.eigenvectors()(0, i);
    rule.weights[static_cast<std::size_t>(i)] = v * v;
    total += v * v;
  }
  for (double& w : rule.weights) w /= total;  // exact normalisation of the measure
  // The rule is symmetric: enforce it so odd moments vanish to rounding.
  for (std::size_t i = 0; i < order / 2; ++i) {
    const std::size_t j = order - 1 - i;
    const double x = 0.5 * (rule.nodes[j] - rule.nodes[i]), w = 0.5 * (rule.weights[i] + rule.weights[j]);
    rule.nodes[i] = -x, rule.nodes[j] = x;
    rule.weights[i] = w, rule.weights[j] = w;
  }
  if (order % 2 == 1) rule.nodes[order / 2] = 0.0;
  return rule;
}

GaussLegendreRule gauss_legendre(std::size_t order) {
  if (order < 1 || order > 200)
    throw std::invalid_argument("gauss_legendre: order = " + std::to_string(order) + " (rule: 1 <= order <= 200)");
  const auto n = static_cast<Eigen::Index>(order);
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(n), off(n > 1 ? n - 1 : 0);
  for (Eigen::Index k = 1; k < n; ++k) {
    const double kk = static_cast<double>(k);
    off(k - 1) = kk / std::sqrt(4.0 * kk * kk - 1.0);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  eigen.computeFromTridiagonal(diagonal, off, Eigen::ComputeEigenvectors);
  GaussLegendreRule rule;
  for (Eigen::Index i = 0; i < n; ++i) {
    rule.nodes.push_back(eigen.eigenvalues()(i));
    rule.weights.push_back(2.0 * eigen.eigenvectors()(0, i) * eigen.eigenvectors()(0, i));
  }
  return rule;
}

Status expectation_by_quadrature(const BitRockLaw& law, const GaussianBitState& state, const FrictionLaw* friction,
                                 BitRockExpectation& out, std::size_t order) noexcept {
  try {
    if (!(state.depth_of_cut_std >= 0.0) || !(state.angular_velocity_std >= 0.0))
      return Status::invalid("expectation_by_quadrature: a standard deviation is negative or NaN");
    const bool random_depth = state.depth_of_cut_std > 0.0, random_speed = state.angular_velocity_std > 0.0;
    const GaussHermiteRule rule = gauss_hermite(order), one{{0.0}, {1.0}};
    const GaussHermiteRule& rd = random_depth ? rule : one;
    const GaussHermiteRule& rw = random_speed ? rule : one;
    const std::size_t nd = rd.nodes.size(), nw = rw.nodes.size(), count = nd * nw;
    std::vector<double> depth(count), speed(count), wob(count), tob(count), wob_slope(count), tob_slope(count);
    for (std::size_t i = 0; i < nd; ++i)
      for (std::size_t j = 0; j < nw; ++j) {
        depth[i * nw + j] = state.depth_of_cut_mean + state.depth_of_cut_std * rd.nodes[i];
        speed[i * nw + j] = state.angular_velocity_mean + state.angular_velocity_std * rw.nodes[j];
      }
    BitRockRequest request;
    request.count = count;
    request.depth_of_cut = depth.data();
    request.angular_velocity = speed.data();
    request.friction = friction;
    request.weight_on_bit = wob.data();
    request.torque_on_bit = tob.data();
    std::vector<double> tob_speed_slope;
    if (!random_depth) {
      request.weight_on_bit_slope = wob_slope.data();
      request.torque_on_bit_slope = tob_slope.data();
    }
    if (!random_speed) {
      tob_speed_slope.assign(count, 0.0);
      request.torque_on_bit_speed_slope = tob_speed_slope.data();
    }
    DRILLSIM_TRY(law.evaluate(request));
    BitRockExpectation e;
    e.torque_on_bit_speed_slope = 0.0;
    for (std::size_t i = 0; i < nd; ++i)
      for (std::size_t j = 0; j < nw; ++j) {
        const std::size_t k = i * nw + j;
        const double w = rd.weights[i] * rw.weights[j];
        e.weight_on_bit += w * wob[k];
        e.torque_on_bit += w * tob[k];
        if (random_depth) {
          // Eq 5.19: k_e = E[(d - mu) f] / sigma^2, with (d - mu) / sigma = the node.
          e.weight_on_bit_slope += w * rd.nodes[i] * wob[k] / state.depth_of_cut_std;
          e.torque_on_bit_slope += w * rd.nodes[i] * tob[k] / state.depth_of_cut_std;
        } else {
          e.weight_on_bit_slope += w * wob_slope[k];
          e.torque_on_bit_slope += w * tob_slope[k];
        }
        // The same for the speed: E[dTOB/d omega] = E[(omega - m) TOB] / s^2, which also counts the jump of a
        // law whose torque changes sign with the direction of rotation.
        if (random_speed)
          e.torque_on_bit_speed_slope += w * rw.nodes[j] * tob[k] / state.angular_velocity_std;
        else
          e.torque_on_bit_speed_slope += w * tob_speed_slope[k];
      }
    out = e;
    return Status::ok();
  } catch (const std::exception& error) {
    return Status::failure(std::string("expectation_by_quadrature: ") + error.what());
  }
}

Status bit_rock_expectation(const BitRockLaw& law, const GaussianBitState& state, const FrictionLaw* friction,
                            BitRockExpectation& out, std::size_t order, bool* closed_form) noexcept {
  const Status status = law.expectation(state, friction, out);
  if (status.code() != StatusCode::not_provided) {
    if (closed_form != nullptr) *closed_form = true;
    if (!status || !std::isnan(out.torque_on_bit_speed_slope)) return status;
    // A closed form without the speed slope: that one term by quadrature, the rest as the law gave it.
    BitRockExpectation integrated;
    DRILLSIM_TRY(expectation_by_quadrature(law, state, friction, integrated, order));
    out.torque_on_bit_speed_slope = integrated.torque_on_bit_speed_slope;
    return Status::ok();
  }
  if (closed_form != nullptr) *closed_form = false;
  return expectation_by_quadrature(law, state, friction, out, order);
}

}  // namespace drillsim::quadrature
