// The torsional finite-element string of seed chapter 3 gathered from its components: the element model
// (M, C, K, the bit DOF, the frame, the rotary speed and weight on bit), the bit-rock and friction laws at the
// bit (eqs 3.5-3.8), the random inputs (white-noise bit torque xi, eq 3.9; optionally a random static friction)
// and the integration plan (central difference or Newmark, checked against its stability limit).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <memory>
#include <string>
#include <vector>

namespace drillsim::torsional {

struct StringSetup {
  const ElementModel* model = nullptr;
  const BitRockLaw* bit_law = nullptr;           // null: no bit-rock interaction (linear string, no stick)
  const FrictionLaw* friction = nullptr;         // null together with bit_law
  const RandomInput* bit_torque = nullptr;       // [random.bit_torque]: xi(t), N m, in slip (always without a law)
  const RandomInput* static_friction = nullptr;  // [random.static_friction]: mu1 per sample, or null
  std::uint64_t seed = 0, bit_torque_stream = 0, static_friction_stream = 0;

  std::size_t dofs = 0, bit = 0;
  bool real_frame = false;
  double top_speed = 0.0;      // Omega, rad/s
  double weight_on_bit = 0.0;  // W, N
  double tolerance = 0.0;      // e, rad/s (eq 3.7)
  double dt = 0.0;
  StructuralSystem system;
  std::shared_ptr<const IntegrationPlan> plan;
  std::string integrator_method;
  std::vector<double> damping_rigid, stiffness_rigid;  // C 1 and K 1 (real-frame drive)
  // A top drive (torsional_bar top_drive = "controller"): the top node is DOF `top`, a second interface DOF of the
  // integrator (interface 1, the bit is 0) loaded by the [controller]'s motor torque, held over each step.
  bool controlled = false;
  std::size_t top = 0;
  const Controller* controller = nullptr;  // set with `controlled`
  std::size_t bit_speed_delay_steps = 0;   // the downhole measurement's delay / dt (controller->uses_bit_speed())
  Spectrum spectrum;
  /// Cutting torque while the bit sticks: the full a + b sin(N omega t) of eq 3.5 (chapter 3: T = T0 + T1 + xi,
  /// eq 3.9, in both stages), or what the bit-rock law returns in stick (harmonic_cutting: a alone, eq 4.7 of
  /// chapter 4).
  bool harmonic_in_stick = true;
  HarmonicTorque harmonic;
  [[nodiscard]] double stick_cutting(double time, double law_value) const noexcept {
    return harmonic_in_stick ? harmonic.mean + harmonic.amplitude * std::sin(harmonic.angular_frequency * time)
                             : law_value;
  }

  /// Frame conversions (docs/torsional-fem.md): the integrator's bit coordinate y is q (seed) or theta (real).
  [[nodiscard]] double sign() const noexcept { return real_frame ? -1.0 : 1.0; }  // g = sign T
  /// Relative speed u = Omega - q'_b (the seed's omega - omega_b) from the integrator's bit velocity.
  [[nodiscard]] double relative_speed(double y_rate) const noexcept { return real_frame ? y_rate : top_speed - y_rate; }
  /// Bit angle in the seed's frame (rotation relative to the top) from the integrator's bit displacement.
  [[nodiscard]] double seed_angle(double y, double time) const noexcept {
    return real_frame ? top_speed * time - y : y;
  }
  /// Whether a random input has a positive variance (otherwise one deterministic run is enough).
  [[nodiscard]] bool random() const noexcept;
  /// The common load of the integrator at `time`: null in the seed's frame, the drive of the top otherwise.
  void drive(double time, std::vector<double>& load) const noexcept;
};

/// Reads the components from the context and plans the integration with `dt`. Throws std::invalid_argument with
/// a message naming the table and key at fault.
StringSetup make_setup(StudyContext& context, double dt, bool harmonic_in_stick);

/// What a controller needs from the string (the top's row of M as J_t, the string below the top clamped there:
/// inertia, static stiffness to the bit, first mode, impedance sqrt(k J)); NaN where the model has none.
ControllerSetup controller_setup(const StringSetup& setup);

/// Wires `controller` to a string whose model has a controlled top (configure(), the measurement delay as a whole
/// number of steps); throws std::invalid_argument naming the key. `controller` null: refuses a controlled top,
/// and a controller on a prescribed top is refused too (one drive per top).
void attach_controller(StringSetup& setup, Controller* controller);

/// The same from explicit components (for tests and benchmarks); `integrator` may be any TimeIntegrator.
StringSetup make_setup(const ElementModel& model, const BitRockLaw* bit_law, const FrictionLaw* friction,
                       const RandomInput* bit_torque, const RandomInput* static_friction,
                       const TimeIntegrator& integrator, double dt, std::uint64_t seed, bool harmonic_in_stick);

}  // namespace drillsim::torsional
