// The single-DOF stick-slip system in the dimensionless form of seed eqs 4.12-4.22 (docs/stick-slip.md),
// assembled from its components: a one-DOF torsional element model, a bit-rock law and a friction law.
//
// The laws stay dimensional (N m, rad/s) so every model shares them; this class is the one place that scales
// them: a dimensionless torque f = T / (2 pi K) and a dimensionless relative speed u = omega_rel / (2 pi omega_n).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

namespace drillsim::sdof {

/// Torques of a block of samples at one instant (dimensionless, structure of arrays).
struct TorqueBlock {
  std::size_t count = 0;
  double time = 0.0;                           // dimensionless t~
  const double* relative_speed = nullptr;      // u = omega~ - v; its sign (bit) is the slip direction
  const std::uint8_t* sticking = nullptr;      // 1: stick (cutting torque a alone, eq 4.7)
  const double* static_coefficient = nullptr;  // per-sample mu1, or null for the law's own
  double* torque = nullptr;                    // out: slip: cutting + friction (RHS of eq 4.22); stick: f_a
  double* capacity = nullptr;                  // out, optional: static capacity f_s = W r_b mu1 / 2 pi K
};

/// Scratch buffers for TorqueBlock evaluations (sized on first use, reused after).
struct TorqueScratch {
  std::vector<double> speed, weight, torque, capacity;
};

class SdofSystem {
 public:
  /// Throws std::invalid_argument (naming the component) if the model is not a one-DOF torsional model with a
  /// weight on bit and a rotary speed, or if the laws refuse the evaluation.
  SdofSystem(const ElementModel& model, const BitRockLaw& bit, const FrictionLaw& friction,
             double nominal_static_coefficient);

  // Dimensional (SI).
  double inertia = 0.0, stiffness = 0.0, damping = 0.0;  // J kg m^2, K N m/rad, C N m s/rad
  double natural_frequency = 0.0;                        // omega_n rad/s (eq 4.13)
  double weight_on_bit = 0.0;                            // W N
  double top_speed = 0.0;                                // omega_0 rad/s
  double static_coefficient = 0.0;                       // nominal mu1

  // Scales.
  double torque_scale = 0.0;  // 2 pi K, N m per unit f
  double speed_scale = 0.0;   // 2 pi omega_n, rad/s per unit of u
  double time_scale = 0.0;    // 1 / omega_n, s per unit t~

  // Dimensionless groups (eqs 4.15-4.19) at the nominal mu1.
  double c = 0.0;                           // C / (J omega_n)
  double stick_speed = 0.0;                 // omega~
  double tolerance = 0.0;                   // e~ = e / (2 pi omega_n)
  double f_a = 0.0, f_s = 0.0, f_k0 = 0.0;  // cutting in stick, static capacity, kinetic friction at u = 0+
  double f1 = 0.0, f2 = 0.0, f0 = 0.0;      // eqs 4.18, 4.19 (f2 without the harmonic), harmonic amplitude
  double omega_1 = 0.0;                     // harmonic angular frequency in t~ (0 without a harmonic)
  bool has_harmonic = false;

  /// Period of the excitation in t~ (2 pi / omega_1; the natural period 2 pi without a harmonic).
  [[nodiscard]] double forcing_period() const noexcept;
  /// x0 = f1 - c omega~ (eq 4.23) for a static capacity f_s.
  [[nodiscard]] double leave_position(double capacity) const noexcept { return f_a + capacity - c * stick_speed; }

  /// Evaluates the bit-rock law for a block (one virtual call per 256 samples).
  [[nodiscard]] Status torque(const TorqueBlock& block, TorqueScratch& scratch) const noexcept;
  /// The same evaluation in the law's units, for a caller that scales in its own loops (the step kernels): the
  /// block's relative_speed in rad/s (u * speed_scale), torque and capacity out in N m (f * torque_scale; f is
  /// their product with 1 / torque_scale). The law reads and writes the caller's arrays: no copies.
  [[nodiscard]] Status law_torque(const TorqueBlock& block, TorqueScratch& scratch) const noexcept;

  /// The groups above as summary scalars (names as in docs/stick-slip.md).
  [[nodiscard]] std::vector<NamedValue> summary() const;

 private:
  const BitRockLaw* bit_;
  const FrictionLaw* friction_;
};

}  // namespace drillsim::sdof
