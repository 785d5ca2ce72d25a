// Plugin kind: top-drive controller. It reads what a rig measures and sets the top-drive motor torque, for a block
// of samples at a time (structure of arrays), so a Monte Carlo solver makes one virtual call per step for the whole
// block and keeps every sample's controller state beside its mechanical state.
//
// Measurements (SI) per sample s at [s]:
//   top_speed        Omega_t, rad/s: the top drive's speed (the encoder on the motor shaft)
//   surface_torque   T_s, N m: the string torque at the top, k (theta_t - theta_b) + c (Omega_t - Omega_b) in a
//                    lumped model (the torque sub or the motor current minus the drive's own inertia torque)
//   bit_speed        Omega_b, rad/s, delayed by Controller::downhole_delay() (a downhole tool's telemetry; a
//                    controller's schema names it `measurement_delay`, s); null unless the controller asks for it
//                    (uses_bit_speed()). The solver keeps the delay line per sample (DelayLine below); the delay
//                    must be a whole number of steps (within 1e-9 relative) or the solver refuses the config.
// Output: the motor torque T_m, N m, per sample, already limited by the drive (below): the controller does not
// know more than the drive can give. The limits of the drive (torque, power) are physical limits of the motor and
// stated in the controller's schema; every step a sample's demand exceeded them is counted (saturation_steps) so a
// solver reports it in summary.json, never silently.
//
// State: state_size() doubles per sample, laid out as state[j * samples + s] (SoA). The solver allocates it per
// block, fills it once with initialise() before the first step and hands it back each step: a controller holds no
// per-sample state of its own, so results do not depend on threads or chunking.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "drillsim/plugin.hpp"

namespace drillsim {

/// What a controller needs from the model it drives, computed by the solver from the model (M, K and the
/// operating point) once before the time loop. NaN: the model has none.
struct ControllerSetup {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  double set_speed = none;             // rad/s, the speed the driller asks for (the operating point's top speed)
  double drive_inertia = none;         // kg m^2, J_t of the top drive
  double string_inertia = none;        // kg m^2, the inertia below the top (the BHA of a lumped model)
  double string_stiffness = none;      // N m/rad, the pipe's torsional stiffness seen from the top
  double first_mode_frequency = none;  // rad/s, the string's first torsional mode with the top clamped
  double pipe_impedance = none;        // N m s/rad, the pipe's characteristic impedance (J' G' per length)^(1/2)
  double dt = none;                    // s, the solver's step
};

/// One block of samples at one step.
struct ControllerBlock {
  std::size_t samples = 0;
  double time = 0.0;                          // s
  double dt = 0.0;                            // s, the step the state advances by
  const double* top_speed = nullptr;          // rad/s, samples
  const double* surface_torque = nullptr;     // N m, samples
  const double* bit_speed = nullptr;          // rad/s, samples, delayed; null unless uses_bit_speed()
  double* state = nullptr;                    // state_size() x samples, SoA: in at t, out at t + dt
  double* motor_torque = nullptr;             // out, N m, samples: the drive's torque over [t, t + dt]
  std::uint64_t* saturation_steps = nullptr;  // in/out, samples: +1 each step the torque or power limit acted
};

/// The drive's limits, one rule for every controller: |T_m| <= max_torque and |T_m Omega_t| <= max_power (the motor's
/// torque and power ratings; infinity: none). Returns the limited torque and sets `saturated` when a limit acted.
[[nodiscard]] inline double limit_motor_torque(double demand, double top_speed, double max_torque, double max_power,
                                               bool& saturated) noexcept {
  double limit = max_torque;
  const double speed = top_speed < 0.0 ? -top_speed : top_speed;
  if (speed * limit > max_power) limit = max_power / speed;
  saturated = demand > limit || demand < -limit;
  return demand > limit ? limit : (demand < -limit ? -limit : demand);
}

/// The delayed downhole measurement of a block: a ring buffer of `delay_steps + 1` values per sample (SoA, slot-major),
/// filled with the value at the start, so that before t = delay the controller reads the initial bit speed (the
/// telemetry's last value before the run). push() stores this step's measurement; delayed() is the one
/// delay_steps pushes before it (delay_steps = 0: the current one).
class DelayLine {
 public:
  DelayLine() = default;
  DelayLine(std::size_t samples, std::size_t delay_steps, const double* initial)
      : samples_(samples), slots_(delay_steps + 1), values_(samples * (delay_steps + 1)), delayed_(samples) {
    for (std::size_t k = 0; k < slots_; ++k)
      for (std::size_t s = 0; s < samples; ++s) values_[k * samples + s] = initial[s];
    for (std::size_t s = 0; s < samples; ++s) delayed_[s] = initial[s];
  }
  /// Stores the measurement of this step and returns the delayed values (samples of them).
  const double* push(const double* measured) {
    for (std::size_t s = 0; s < samples_; ++s) values_[head_ * samples_ + s] = measured[s];
    const std::size_t oldest = (head_ + 1) % slots_;  // delay_steps pushes ago (head_ itself when slots_ = 1)
    for (std::size_t s = 0; s < samples_; ++s) delayed_[s] = values_[oldest * samples_ + s];
    head_ = oldest;
    return delayed_.data();
  }
  [[nodiscard]] std::size_t delay_steps() const noexcept { return slots_ - 1; }

 private:
  std::size_t samples_ = 0, slots_ = 1, head_ = 0;
  std::vector<double> values_, delayed_;
};

class Controller : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::controller;
  ~Controller() override;

  /// Fixes the gains (auto-tuned from the setup where the user gave none); called once before the time loop.
  /// An invalid Status (with the key of the parameter) when the setup lacks what the tuning rule needs.
  virtual Status configure(const ControllerSetup& setup) noexcept = 0;

  [[nodiscard]] virtual std::size_t state_size() const noexcept = 0;
  [[nodiscard]] virtual bool uses_bit_speed() const noexcept { return false; }
  /// Delay of the downhole bit-speed measurement (s); 0 when uses_bit_speed() is false.
  [[nodiscard]] virtual double downhole_delay() const noexcept { return 0.0; }

  /// The state at steady rotation at the set speed with the steady surface torque `steady_torque` (N m: the drive
  /// then holds the string without transient), one sample after another.
  virtual Status initialise(std::size_t samples, const double* steady_torque, double* state) const noexcept = 0;

  /// Motor torque for a block, advancing the state by block.dt.
  virtual Status control(const ControllerBlock& block) const noexcept = 0;

  /// The gains in use (after configure), for summary.json: keys end in their SI unit.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> gains() const { return {}; }
};

}  // namespace drillsim
