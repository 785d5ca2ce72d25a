#include "sdof_system.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace drillsim::sdof {

namespace {
constexpr double two_pi = 6.283185307179586476925286766559;

double required(double value, const std::string& name) {
  if (std::isfinite(value)) return value;
  throw std::invalid_argument("the [model] plugin has no " + name +
                              " in its operating point; the stick-slip solver needs a one-DOF torsional model "
                              "with a weight on bit and a rotary speed, e.g. sdof_torsional");
}
}  // namespace

SdofSystem::SdofSystem(const ElementModel& model, const BitRockLaw& bit, const FrictionLaw& friction,
                       double nominal_static_coefficient)
    : bit_(&bit), friction_(&friction) {
  if (model.dof_count() != 1)
    throw std::invalid_argument("the [model] plugin has " + std::to_string(model.dof_count()) +
                                " DOFs; the single-DOF stick-slip solver needs exactly 1 (e.g. sdof_torsional)");
  Status status = model.assemble(&inertia, &damping, &stiffness);
  if (!status) throw std::invalid_argument("[model] assemble failed: " + status.message());
  if (!(inertia > 0.0) || !(stiffness > 0.0) || !(damping >= 0.0))
    throw std::invalid_argument("[model] gives J = " + std::to_string(inertia) + ", K = " + std::to_string(stiffness) +
                                ", C = " + std::to_string(damping) + " (rule: J > 0, K > 0, C >= 0)");
  const OperatingPoint point = model.operating_point();
  weight_on_bit = required(point.weight_on_bit, "weight on bit");
  top_speed = required(point.top_speed, "top speed");
  static_coefficient =
      std::isfinite(nominal_static_coefficient) ? nominal_static_coefficient : friction.static_coefficient();

  natural_frequency = std::sqrt(stiffness / inertia);  // eq 4.13
  torque_scale = two_pi * stiffness;                   // 2 pi J omega_n^2 (eqs 4.18, 4.19)
  speed_scale = two_pi * natural_frequency;            // x = phi / 2 pi, t~ = omega_n t (eqs 4.12, 4.14)
  time_scale = 1.0 / natural_frequency;
  c = damping / (inertia * natural_frequency);           // eq 4.15
  stick_speed = top_speed / speed_scale;                 // eq 4.16 in x units (shared notes)
  tolerance = friction.stick_tolerance() / speed_scale;  // eq 4.10

  HarmonicTorque harmonic;
  if (bit.harmonic_torque(top_speed, harmonic)) {
    has_harmonic = harmonic.amplitude != 0.0 && harmonic.angular_frequency != 0.0;
    f0 = harmonic.amplitude / torque_scale;
    omega_1 = harmonic.angular_frequency * time_scale;  // eq 4.17
  }

  // f_a and f_s from the law in stick, f2 from the law in slip at u = 0+ and t = 0 (sin(0) = 0).
  TorqueScratch scratch;
  const double zero_speed = 0.0, mu1 = static_coefficient;
  double stick_torque = 0.0, capacity = 0.0, slip_torque = 0.0;
  const std::uint8_t stuck = 1, slipping = 0;
  status = torque({1, 0.0, &zero_speed, &stuck, &mu1, &stick_torque, &capacity}, scratch);
  if (status) status = torque({1, 0.0, &zero_speed, &slipping, &mu1, &slip_torque, nullptr}, scratch);
  if (!status) throw std::invalid_argument("[bit_rock] evaluation failed: " + status.message());
  f_a = stick_torque;
  f_s = capacity;
  f_k0 = slip_torque - f_a;
  f1 = f_a + f_s;    // eq 4.18
  f2 = slip_torque;  // eq 4.19 without the harmonic
}

double SdofSystem::forcing_period() const noexcept {
  constexpr double period_without_harmonic = two_pi;  // the natural period in t~
  return has_harmonic ? two_pi / std::abs(omega_1) : period_without_harmonic;
}

Status SdofSystem::torque(const TorqueBlock& block, TorqueScratch& s) const noexcept {
  try {
    if (s.speed.size() < block.count) {
      s.speed.resize(block.count);
      s.torque.resize(block.count);
      s.capacity.resize(block.count);
    }
  } catch (const std::exception& error) {
    return Status::failure(std::string("stick-slip solver: out of memory: ") + error.what());
  }
  for (std::size_t i = 0; i < block.count; ++i) s.speed[i] = block.relative_speed[i] * speed_scale;
  TorqueBlock law = block;
  law.relative_speed = s.speed.data();
  law.torque = s.torque.data();
  law.capacity = block.capacity != nullptr ? s.capacity.data() : nullptr;
  DRILLSIM_TRY(law_torque(law, s));
  const double inverse = 1.0 / torque_scale;
  for (std::size_t i = 0; i < block.count; ++i) block.torque[i] = s.torque[i] * inverse;
  if (block.capacity != nullptr)
    for (std::size_t i = 0; i < block.count; ++i) block.capacity[i] = s.capacity[i] * inverse;
  return Status::ok();
}

Status SdofSystem::law_torque(const TorqueBlock& block, TorqueScratch& s) const noexcept {
  try {
    if (s.weight.size() < block.count) s.weight.assign(block.count, weight_on_bit);
  } catch (const std::exception& error) {
    return Status::failure(std::string("stick-slip solver: out of memory: ") + error.what());
  }
  BitRockRequest request;
  request.count = block.count;
  request.time = block.time * time_scale;
  request.top_speed = top_speed;
  request.angular_velocity = block.relative_speed;
  request.sticking = block.sticking;
  request.friction = friction_;
  request.static_coefficient = block.static_coefficient;
  request.applied_weight_on_bit = s.weight.data();
  request.torque_on_bit = block.torque;
  request.static_torque_capacity = block.capacity;
  return bit_->evaluate(request);
}

std::vector<NamedValue> SdofSystem::summary() const {
  return {{"c", c},
          {"f1", f1},
          {"f2", f2},
          {"f0", f0},
          {"omega_tilde", stick_speed},
          {"omega_1", omega_1},
          {"xi", c / 2.0},  // eq 4.36
          {"stick_tolerance", tolerance},
          {"f_cutting", f_a},
          {"f_static", f_s},
          {"f_kinetic", f_k0},
          {"leave_x", leave_position(f_s)},
          {"omega_n_rad_s", natural_frequency},
          {"J_kg_m2", inertia},
          {"K_N_m_per_rad", stiffness},
          {"C_N_m_s_per_rad", damping},
          {"weight_on_bit_N", weight_on_bit},
          {"top_speed_rpm", top_speed * 60.0 / two_pi}};
}

}  // namespace drillsim::sdof
