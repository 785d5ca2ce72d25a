// Plugin kind: bit-rock interaction law, weight and torque on bit (seed eqs 3.5, 4.7, 5.7-5.13).
#pragma once

#include <cstddef>
#include <cstdint>

#include "drillsim/friction_law.hpp"
#include "drillsim/plugin.hpp"

namespace drillsim {

/// Bit state for a block of samples (structure of arrays). Inputs a law does not use may be null.
struct BitRockRequest {
  std::size_t count = 0;
  double time = 0.0;                          // s
  double top_speed = 0.0;                     // rad/s, imposed rotary speed (harmonic excitation frequency)
  const double* depth_of_cut = nullptr;       // m per revolution
  const double* axial_velocity = nullptr;     // m/s, positive downwards
  const double* angular_velocity = nullptr;   // rad/s
  const std::uint8_t* sticking = nullptr;     // 1 while the bit sticks
  const FrictionLaw* friction = nullptr;      // for laws with a friction component
  double* weight_on_bit = nullptr;            // N, out (null for purely torsional laws)
  double* torque_on_bit = nullptr;            // N m, out
  double* weight_on_bit_slope = nullptr;      // N/m, out, optional: d WOB / d depth of cut
  double* torque_on_bit_slope = nullptr;      // N m/m, out, optional: d TOB / d depth of cut
};

/// Depth of cut and bit speed as independent Gaussians (statistical linearisation, seed eqs 5.22-5.31).
struct GaussianBitState {
  double depth_of_cut_mean = 0.0, depth_of_cut_std = 0.0;          // m
  double angular_velocity_mean = 0.0, angular_velocity_std = 0.0;  // rad/s
};

struct BitRockExpectation {
  double weight_on_bit = 0.0, torque_on_bit = 0.0;              // E[WOB] N, E[TOB] N m
  double weight_on_bit_slope = 0.0, torque_on_bit_slope = 0.0;  // E[dWOB/dd] N/m, E[dTOB/dd] N m/m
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
};

}  // namespace drillsim
