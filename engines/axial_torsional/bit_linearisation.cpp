#include "bit_linearisation.hpp"

#include <cmath>
#include <drillsim/gauss_hermite.hpp>

namespace drillsim::at {

GaussianBitState BitLineariser::bit_state_of(const GaussianState& state) const {
  const auto n = static_cast<Eigen::Index>(system_.dofs);
  const auto a = static_cast<Eigen::Index>(system_.bit_axial), t = static_cast<Eigen::Index>(system_.bit_torsional);
  GaussianBitState s;
  s.depth_of_cut_mean = state.mean(a);
  s.depth_of_cut_std = std::sqrt(std::max(0.0, state.covariance(a, a)));
  s.angular_velocity_mean = system_.top_speed + state.mean(n + t);
  s.angular_velocity_std = std::sqrt(std::max(0.0, state.covariance(n + t, n + t)));
  return s;
}

Status BitLineariser::operator()(const GaussianState& state, std::size_t, EquivalentLinearSystem& out) {
  bit_state_ = bit_state_of(state);
  if (options_.force_quadrature) {
    closed_form_ = false;
    DRILLSIM_TRY(quadrature::expectation_by_quadrature(*system_.law, bit_state_, system_.friction, expectation_,
                                                       options_.quadrature_order));
  } else {
    DRILLSIM_TRY(quadrature::bit_rock_expectation(*system_.law, bit_state_, system_.friction, expectation_,
                                                  options_.quadrature_order, &closed_form_));
  }
  const double mu = bit_state_.depth_of_cut_mean;
  out.stiffness.column = system_.bit_axial;
  out.stiffness.entries = {{system_.bit_axial, expectation_.weight_on_bit_slope},
                           {system_.bit_torsional, expectation_.torque_on_bit_slope}};
  out.load = load_;
  out.load(static_cast<Eigen::Index>(system_.bit_axial)) -=
      expectation_.weight_on_bit - expectation_.weight_on_bit_slope * mu;
  // TOB^e also follows the bit speed, c (omega - E omega) with c = E[dTOB/d omega]: an equivalent damping at the
  // bit (our addition to eqs 5.20-5.29; off with speed_slope = false, the seed's linearisation).
  const double speed_slope = options_.speed_slope ? expectation_.torque_on_bit_speed_slope : 0.0;
  if (!std::isfinite(speed_slope))
    return Status::failure("statistical linearisation: the bit-rock law returned E[dTOB/d omega] = " +
                           std::to_string(speed_slope));
  out.damping.dof = system_.bit_torsional;
  out.damping.value = speed_slope;
  const double relative_speed_mean = bit_state_.angular_velocity_mean - system_.top_speed;  // E[v_t]
  out.load(static_cast<Eigen::Index>(system_.bit_torsional)) -=
      expectation_.torque_on_bit - expectation_.torque_on_bit_slope * mu - speed_slope * relative_speed_mean;
  return Status::ok();
}

}  // namespace drillsim::at
