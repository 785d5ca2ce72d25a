// The drag-bit interaction law of seed chapter 5 (eqs 5.7-5.13, after Detournay and Richard [41, 181]) and its
// statistical linearisation under a Gaussian depth of cut (eqs 5.22-5.31, Appendix B), as pure code.
//
// Depth of cut d (m; the bit's axial displacement from the rock face, section 5.4), n blades, bit radius R_b:
//   W_f = 0 (d <= 0),  k_c n d (0 < d < d*),  R_b sigma n l (d >= d*),   d* = R_b sigma l / k_c   (eq 5.9)
//   T_f = r R_b u W_f / 2                                                                   (eq 5.10)
//   W_c = zeta eps R_b n d,  T_c = eps R_b^2 n d / 2   for d > 0, else 0                    (eqs 5.12, 5.13)
// sigma is the rock contact stress here; in eqs 5.22-5.31 the same letter is the standard deviation of d (shared
// notes): this code calls them contact_stress and std. Eq 5.26 writes xi for eq 5.12's zeta (the same 0.8).
#pragma once

#include <cstdint>

namespace drillsim::at {

struct DragBitParameters {
  double bit_radius = 0.22;           // R_b, m
  std::int64_t blades = 3;            // n
  double contact_stiffness = 37.5e6;  // k_c, N/m per blade
  double contact_stress = 45e6;       // sigma, Pa
  double wear_flat_length = 0.005;    // l, m
  double friction_arm_factor = 1.3;   // r, 1 (1 .. 4/3)
  double specific_energy = 45e6;      // eps, Pa = J/m^3
  double force_ratio = 0.8;           // zeta (xi in eq 5.26), 1
};

/// The three components at one depth of cut and their slopes d/dd. At d = 0 exactly the slopes are those of
/// the contact branch (right derivatives), so a Newton solve started at the rock face sees the rock's stiffness.
struct DragBitPoint {
  double friction_weight = 0.0, cutting_weight = 0.0, cutting_torque = 0.0;  // W_f, W_c, T_c
  double friction_weight_slope = 0.0, cutting_weight_slope = 0.0, cutting_torque_slope = 0.0;
};

/// Eqs 5.22-5.29 for d ~ N(mean, std^2): equivalent stiffness k_i^e and offset f_i^0 of each component, with
/// f_i^e = k_i^e d + f_i^0 (eq 5.15); k2e, f2^0 (eqs 5.24, 5.25) are friction_torque_arm() E(u) times k1e, f1^0.
struct DragBitLinearisation {
  double k1 = 0.0, f1 = 0.0;  // W_f: eqs 5.22, 5.23
  double k3 = 0.0, f3 = 0.0;  // W_c: eqs 5.26, 5.27
  double k4 = 0.0, f4 = 0.0;  // T_c: eqs 5.28, 5.29
};

class DragBitLaw {
 public:
  /// Throws std::invalid_argument naming the parameter when d* = R_b sigma l / k_c is not positive.
  explicit DragBitLaw(const DragBitParameters& parameters);

  [[nodiscard]] const DragBitParameters& parameters() const noexcept { return p_; }
  [[nodiscard]] double critical_depth() const noexcept { return critical_; }  // d*, eq 5.9
  /// r R_b / 2: T_f = friction_torque_arm() u W_f (eq 5.10).
  [[nodiscard]] double friction_torque_arm() const noexcept { return 0.5 * p_.friction_arm_factor * p_.bit_radius; }
  /// Nominal slopes k1 = k_c n and k3 = zeta eps R_b n, the denominators of Figs 5.6 and 5.11.
  [[nodiscard]] double contact_slope() const noexcept { return p_.contact_stiffness * blades(); }
  [[nodiscard]] double cutting_weight_slope() const noexcept {
    return p_.force_ratio * p_.specific_energy * p_.bit_radius * blades();
  }
  [[nodiscard]] double cutting_torque_slope() const noexcept {
    return 0.5 * p_.specific_energy * p_.bit_radius * p_.bit_radius * blades();
  }
  /// The saturated wear-flat force R_b sigma n l (eq 5.9, d >= d*).
  [[nodiscard]] double saturated_friction_weight() const noexcept {
    return p_.bit_radius * p_.contact_stress * blades() * p_.wear_flat_length;
  }

  [[nodiscard]] DragBitPoint at(double depth) const noexcept;
  /// Depth of cut that carries a weight on bit `weight` > 0 (the inverse of W_f + W_c; eqs 5.9, 5.12).
  [[nodiscard]] double depth_for_weight(double weight) const noexcept;
  /// Eqs 5.22-5.31; std = 0 gives the deterministic slopes and offsets at the mean.
  [[nodiscard]] DragBitLinearisation linearise(double mean, double std) const noexcept;

 private:
  [[nodiscard]] double blades() const noexcept { return static_cast<double>(p_.blades); }
  DragBitParameters p_;
  double critical_ = 0.0;
};

}  // namespace drillsim::at
