// Plugin kind: bit-rock interaction law, weight and torque on bit (seed eqs 3.5, 4.7, 5.7-5.13).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "drillsim/friction_law.hpp"
#include "drillsim/plugin.hpp"

namespace drillsim {

/// Bit state for a block of samples (structure of arrays). Inputs a law does not use may be null.
///
/// Sign convention: `angular_velocity` is the bit's rotation relative to the rock (rad/s, positive in the
/// drilling direction; the seed's omega_0 - omega_b in the frame where the ground rotates). The torque on bit
/// resists it: a law returns the resisting torque, positive for forward rotation. Its sign at exactly zero
/// speed follows the sign bit of the value (std::copysign), so a caller passes -0.0 for a bit about to slip
/// backwards. While `sticking` is 1, torque_on_bit holds only the part the law prescribes in stick (the cutting
/// torque, eq 4.7: a alone); the friction in stick is a reaction the solver computes, bounded by
/// static_torque_capacity (eq 4.8).
struct BitRockRequest {
  std::size_t count = 0;
  double time = 0.0;                              // s
  double top_speed = 0.0;                         // rad/s, imposed rotary speed (harmonic excitation frequency)
  const double* depth_of_cut = nullptr;           // m per revolution
  const double* axial_velocity = nullptr;         // m/s, positive downwards
  const double* angular_velocity = nullptr;       // rad/s, bit relative to rock (see above)
  const std::uint8_t* sticking = nullptr;         // 1 while the bit sticks
  const FrictionLaw* friction = nullptr;          // for laws with a friction component
  const double* static_coefficient = nullptr;     // 1, optional: per-sample static friction (random mu1)
  const double* applied_weight_on_bit = nullptr;  // N, in: for laws that take the WOB as given (eqs 3.6, 4.8, 4.9)
  double* weight_on_bit = nullptr;                // N, out (null for purely torsional laws)
  double* torque_on_bit = nullptr;                // N m, out
  double* weight_on_bit_slope = nullptr;          // N/m, out, optional: d WOB / d depth of cut
  double* torque_on_bit_slope = nullptr;          // N m/m, out, optional: d TOB / d depth of cut
  double* torque_on_bit_speed_slope = nullptr;    // N m s/rad, out, optional: d TOB / d angular_velocity in slip
  double* static_torque_capacity = nullptr;       // N m, out, optional: largest friction torque held in stick
};

/// The periodic part of a law's slip torque, TOB(t) = mean + amplitude sin(angular_frequency t) + friction,
/// for laws of that form (seed eqs 3.5, 4.7). Solvers use it for the excitation period and for reports
/// (the dimensionless f0 and omega_1 of eqs 4.17, 4.19).
struct HarmonicTorque {
  double mean = 0.0;               // N m
  double amplitude = 0.0;          // N m
  double angular_frequency = 0.0;  // rad/s
};

/// Depth of cut and bit speed as independent Gaussians (statistical linearisation, seed eqs 5.22-5.31).
struct GaussianBitState {
  double depth_of_cut_mean = 0.0, depth_of_cut_std = 0.0;          // m
  double angular_velocity_mean = 0.0, angular_velocity_std = 0.0;  // rad/s
};

struct BitRockExpectation {
  double weight_on_bit = 0.0, torque_on_bit = 0.0;              // E[WOB] N, E[TOB] N m
  double weight_on_bit_slope = 0.0, torque_on_bit_slope = 0.0;  // E[dWOB/dd] N/m, E[dTOB/dd] N m/m
  // E[dTOB/d omega] (N m s/rad): the torque's slope with bit speed, an equivalent damping at the bit (negative for
  // a velocity-weakening friction law). NaN: the law's closed form has none, and the solver integrates it by
  // Gauss-Hermite quadrature (Stein's lemma, E[(omega - m) TOB] / s^2).
  double torque_on_bit_speed_slope = std::numeric_limits<double>::quiet_NaN();
  // Optional, for reports (NaN when a law has no such parts): for a law made of a wear-flat contact part and a
  // cutting part, each part's equivalent stiffness over its nominal one, k1e/k1 and k3e/k3 (eqs 5.22, 5.26;
  // Figs 5.6, 5.11), and the mean friction coefficient E(u) the law used (section 5.5.1).
  double contact_stiffness_ratio = std::numeric_limits<double>::quiet_NaN();
  double cutting_stiffness_ratio = std::numeric_limits<double>::quiet_NaN();
  double friction_coefficient = std::numeric_limits<double>::quiet_NaN();
};

class BitRockLaw : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::bit_rock_law;
  ~BitRockLaw() override;

  virtual Status evaluate(const BitRockRequest& request) const noexcept = 0;

  /// Closed-form expectations under a Gaussian state. A law without them returns not_provided and the
  /// solver falls back to Gauss-Hermite quadrature of evaluate().
  virtual Status expectation(const GaussianBitState& state, const FrictionLaw* friction,
                             BitRockExpectation& out) const noexcept;

  /// The harmonic cutting torque at rotary speed `top_speed` (rad/s). A law without one returns not_provided.
  virtual Status harmonic_torque(double /*top_speed*/, HarmonicTorque& /*out*/) const noexcept {
    return Status::not_provided("this bit-rock law has no harmonic cutting torque");
  }
};

}  // namespace drillsim
