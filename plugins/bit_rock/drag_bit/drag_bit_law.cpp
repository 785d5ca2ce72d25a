#include "drag_bit_law.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace drillsim::at {

namespace {

constexpr double sqrt_two = 1.41421356237309504880168872420969808;
constexpr double inverse_sqrt_two_pi = 0.398942280401432677939946059934381868;

std::string number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// erf(b) - erf(a) for a <= b without cancellation in either tail.
double erf_difference(double a, double b) {
  if (a >= 0.0) return std::erfc(a) - std::erfc(b);
  if (b <= 0.0) return std::erfc(-b) - std::erfc(-a);
  return std::erf(b) - std::erf(a);
}

}  // namespace

DragBitLaw::DragBitLaw(const DragBitParameters& parameters) : p_(parameters) {
  critical_ = p_.bit_radius * p_.contact_stress * p_.wear_flat_length / p_.contact_stiffness;  // eq 5.9
  if (!(critical_ > 0.0) || !std::isfinite(critical_)) {
    const char* key = !(p_.wear_flat_length > 0.0) ? "wear_flat_length"
                      : !(p_.contact_stress > 0.0) ? "contact_stress"
                      : !(p_.bit_radius > 0.0)     ? "bit_radius"
                                                   : "contact_stiffness";
    throw std::invalid_argument("parameter '" + std::string(key) +
                                "' gives a critical depth of cut d* = R_b sigma l / k_c = " + number(critical_) +
                                " m (bit_radius " + number(p_.bit_radius) + " m, contact_stress " +
                                number(p_.contact_stress) + " Pa, wear_flat_length " + number(p_.wear_flat_length) +
                                " m, contact_stiffness " + number(p_.contact_stiffness) +
                                " N/m; rule: d* > 0 and finite, eq 5.9)");
  }
}

DragBitPoint DragBitLaw::at(double d) const noexcept {
  DragBitPoint out;
  if (d < 0.0) return out;  // bit bounce: contact lost (section 5.4)
  const double k1 = contact_slope();
  if (d < critical_) {
    out.friction_weight = k1 * d;
    out.friction_weight_slope = k1;
  } else {
    out.friction_weight = saturated_friction_weight();
  }
  out.cutting_weight = cutting_weight_slope() * d;
  out.cutting_weight_slope = cutting_weight_slope();
  out.cutting_torque = cutting_torque_slope() * d;
  out.cutting_torque_slope = cutting_torque_slope();
  return out;
}

double DragBitLaw::depth_for_weight(double weight) const noexcept {
  if (!(weight > 0.0)) return 0.0;
  const double below = weight / (contact_slope() + cutting_weight_slope());
  if (below < critical_) return below;
  return (weight - saturated_friction_weight()) / cutting_weight_slope();
}

DragBitLinearisation DragBitLaw::linearise(double mean, double std) const noexcept {
  DragBitLinearisation out;
  const double k1 = contact_slope(), k3 = cutting_weight_slope(), k4 = cutting_torque_slope();
  if (!(std > 0.0)) {
    const DragBitPoint p = at(mean);
    out.k1 = p.friction_weight_slope, out.f1 = p.friction_weight - out.k1 * mean;
    out.k3 = p.cutting_weight_slope, out.f3 = p.cutting_weight - out.k3 * mean;
    out.k4 = p.cutting_torque_slope, out.f4 = p.cutting_torque - out.k4 * mean;
    return out;
  }
  const double y1 = -mean / (sqrt_two * std);               // eq 5.30
  const double y2 = (critical_ - mean) / (sqrt_two * std);  // eq 5.31
  const double g1 = std::exp(-y1 * y1), g2 = std::exp(-y2 * y2);
  const double above_zero = std::erfc(y1);  // 1 - erf(y1) = 2 P(d > 0)
  const double above_critical = std::erfc(y2);
  out.k1 = 0.5 * k1 * erf_difference(y1, y2);                                                                // eq 5.22
  out.f1 = k1 * std * inverse_sqrt_two_pi * (g1 - g2) + 0.5 * saturated_friction_weight() * above_critical;  // 5.23
  out.k3 = 0.5 * k3 * above_zero;                                                                            // eq 5.26
  out.f3 = k3 * std * inverse_sqrt_two_pi * g1;                                                              // eq 5.27
  out.k4 = 0.5 * k4 * above_zero;                // eq 5.28: eps R_b^2 n / 4 (1 - erf y1)
  out.f4 = k4 * std * inverse_sqrt_two_pi * g1;  // eq 5.29: eps R_b^2 n sigma / (2 sqrt(2 pi)) e^-y1^2
  return out;
}

}  // namespace drillsim::at
