// The top-drive speed loop every controller plugin of plugins/control/ shares: a PI speed controller whose speed
// reference may be lowered by the high-passed surface torque (torque feedback), with the drive's torque and power
// limits and conditional integration (the integrator holds while the drive is at a limit: no wind-up).
//   Omega_ref = Omega_set - h (T_s - L),          L' = (T_s - L) / tau      (L: the low-passed surface torque)
//   T_demand  = kp (Omega_ref - Omega_t) + I,     I' = ki (Omega_ref - Omega_t) while unsaturated
//   T_m       = limit(T_demand)                   |T_m| <= max_torque, |T_m Omega_t| <= max_power
// h = 0 is the plain PI speed loop (pi_speed, tuned_speed). With h > 0 the top drive gives way to torque swings
// faster than tau, so it acts as a damper of impedance 1 / h on the string at its first mode (soft_torque: Jansen
// & van den Steen 1995, J. Sound Vib. 179(4); impedance_matching: Dwars 2015, SPE/IADC-173037-MS). The
// controllers differ only in how they tune (kp, ki, h, tau): docs/control.md.
// measured_speed = "bit" closes the same loop on the delayed downhole bit speed instead of Omega_t (downhole
// feedback, docs/control.md section 9b); the default "top" is the loop above, bit for bit.
// State per sample (SoA, ControllerBlock::state): [0] I (N m), [1] L (N m).
#pragma once

#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <string>
#include <utility>
#include <vector>

namespace drillsim::control {

struct SpeedLoopGains {
  double speed_gain = 0.0;         // kp, N m s/rad
  double integral_gain = 0.0;      // ki, N m/rad
  double torque_compliance = 0.0;  // h, rad/(N m s)
  double filter_time = 0.0;        // tau, s (unused when h = 0)
};

/// The schema entries every controller has: the drive's limits and the gain override.
inline void add_drive_parameters(Schema& schema) {
  schema.push_back(real("max_torque", "N m", "the drive's torque rating: |T_m| never exceeds it").above(0.0));
  schema.push_back(real("max_power", "W", "the drive's power rating: |T_m Omega_t| never exceeds it").above(0.0));
  schema.push_back(choice("tuning", {"model", "given"},
                          "model: gains from the string's first torsional mode and impedance (docs/control.md); "
                          "given: speed_gain and integral_gain as written")
                       .otherwise(std::string("model")));
  schema.push_back(
      real("speed_gain", "N m s/rad", "kp of the PI speed loop (tuning = given)").at_least(0.0).otherwise(0.0));
  schema.push_back(
      real("integral_gain", "N m/rad", "ki of the PI speed loop (tuning = given)").at_least(0.0).otherwise(0.0));
  schema.push_back(choice("measured_speed", {"top", "bit"},
                          "the speed the loop holds at the set speed: top (the drive's encoder) or bit (a downhole "
                          "tool's telemetry, delayed by measurement_delay; docs/control.md section 9b)")
                       .otherwise(std::string("top")));
  schema.push_back(real("measurement_delay", "s",
                        "delay of the downhole bit-speed measurement (measured_speed = bit): a whole number of "
                        "the solver's steps, refused otherwise")
                       .at_least(0.0)
                       .otherwise(0.0));
}

class SpeedLoop {
 public:
  /// Reads the drive parameters; refuses gains written with tuning = model, and tuning = given without them.
  explicit SpeedLoop(const ParameterSet& p)
      : max_torque_(p.real("max_torque")),
        max_power_(p.real("max_power")),
        given_(p.text("tuning") == "given"),
        // The schema always gives both keys; a parameter set built by hand (the unit tests) may leave them out.
        bit_(p.has("measured_speed") && p.text("measured_speed") == "bit"),
        delay_(p.has("measurement_delay") ? p.real("measurement_delay") : 0.0) {
    if (!bit_ && delay_ != 0.0)
      throw ParameterError("measurement_delay",
                           "is written but measured_speed = \"top\" reads the drive's own encoder without delay "
                           "(rule: measured_speed = \"bit\" to feed back a delayed downhole measurement)");
    gains_.speed_gain = p.real("speed_gain");
    gains_.integral_gain = p.real("integral_gain");
    for (const char* key : {"speed_gain", "integral_gain"}) {
      if (given_ && !(p.real(key) > 0.0))
        throw ParameterError(key, "tuning = \"given\" needs a positive " + std::string(key));
      if (!given_ && p.real(key) != 0.0)
        throw ParameterError(key, std::string(key) +
                                      " is written but tuning = \"model\" computes it (rule: write "
                                      "tuning = \"given\" to use your gains)");
    }
  }

  [[nodiscard]] bool given() const noexcept { return given_; }
  [[nodiscard]] bool reads_bit() const noexcept { return bit_; }
  [[nodiscard]] double delay() const noexcept { return bit_ ? delay_ : 0.0; }
  [[nodiscard]] const SpeedLoopGains& gains() const noexcept { return gains_; }
  void set_gains(const SpeedLoopGains& gains) noexcept { gains_ = gains; }
  void set_speed(double set_speed) noexcept { set_speed_ = set_speed; }

  /// The first mode and the drive inertia every tuning rule needs, or an invalid Status.
  static Status require(const ControllerSetup& s) {
    for (const auto& [value, name] :
         {std::pair{s.set_speed, "a top speed (the set speed)"}, std::pair{s.drive_inertia, "the top drive's inertia"},
          std::pair{s.first_mode_frequency, "a first torsional mode"},
          std::pair{s.string_inertia, "the string's inertia"}})
      if (!(value > 0.0) || !std::isfinite(value))
        return Status::invalid(std::string("the controller needs ") + name + " from the model");
    return Status::ok();
  }

  /// A stiff speed loop: closed-loop bandwidth omega_c = 5 omega_1, critically damped on the drive inertia alone
  /// (kp = 2 omega_c J_t, ki = omega_c^2 J_t): the drive holds its speed against the string's swings.
  static SpeedLoopGains stiff(const ControllerSetup& s) {
    const double omega_c = 5.0 * s.first_mode_frequency;
    return {2.0 * omega_c * s.drive_inertia, omega_c * omega_c * s.drive_inertia, 0.0, 0.0};
  }

  [[nodiscard]] std::vector<std::pair<std::string, double>> report() const {
    std::vector<std::pair<std::string, double>> out = {{"speed_gain_N_m_s_per_rad", gains_.speed_gain},
                                                       {"integral_gain_N_m_per_rad", gains_.integral_gain},
                                                       {"torque_compliance_rad_per_N_m_s", gains_.torque_compliance},
                                                       {"filter_time_s", gains_.filter_time},
                                                       {"max_torque_N_m", max_torque_},
                                                       {"max_power_W", max_power_},
                                                       {"set_speed_rad_per_s", set_speed_}};
    // Only a bit-speed loop reports its measurement, so a top-speed loop's summary keeps its keys.
    if (bit_) out.emplace_back("bit_speed_measurement_delay_s", delay_);
    return out;
  }

  static constexpr std::size_t state_size = 2;

  void initialise(std::size_t samples, const double* steady_torque, double* state) const noexcept {
    for (std::size_t i = 0; i < samples; ++i) state[i] = state[samples + i] = steady_torque[i];
  }

  void control(const ControllerBlock& b) const noexcept {
    const SpeedLoopGains& g = gains_;
    const std::size_t n = b.samples;
    double* integral = b.state;
    double* low = b.state + n;
    // Exact discretisation of the first-order low-pass over the step (stable for any dt / tau).
    const double blend =
        g.torque_compliance > 0.0 ? -std::expm1(-b.dt / g.filter_time) : 0.0;  // 1 - e^-x, no cancellation
    // measured_speed = bit: the loop holds the (delayed) downhole speed; the drive's power limit stays on the top.
    const double* measured = bit_ ? b.bit_speed : b.top_speed;
    for (std::size_t i = 0; i < n; ++i) {
      const double reference = set_speed_ - g.torque_compliance * (b.surface_torque[i] - low[i]);
      const double error = reference - measured[i];
      bool saturated = false;
      b.motor_torque[i] =
          limit_motor_torque(g.speed_gain * error + integral[i], b.top_speed[i], max_torque_, max_power_, saturated);
      if (saturated)
        ++b.saturation_steps[i];
      else
        integral[i] += g.integral_gain * error * b.dt;
      low[i] += blend * (b.surface_torque[i] - low[i]);
    }
  }

 private:
  double max_torque_, max_power_;
  bool given_;
  bool bit_;      // measured_speed = bit
  double delay_;  // s, measurement_delay
  SpeedLoopGains gains_ = {};
  double set_speed_ = 0.0;
};

/// The plugin class of one controller: `Tuning::tune(setup, given_gains)` returns the gains, `Tuning::schema()` adds
/// the rule's own parameters.
template <class Tuning>
class SpeedLoopController final : public Controller {
 public:
  static Schema schema() {
    Schema s;
    add_drive_parameters(s);
    Tuning::add_parameters(s);
    return s;
  }
  explicit SpeedLoopController(const ParameterSet& p) : loop_(p), tuning_(p) {}

  Status configure(const ControllerSetup& setup) noexcept override {
    try {
      DRILLSIM_TRY(SpeedLoop::require(setup));
      loop_.set_speed(setup.set_speed);
      SpeedLoopGains gains = tuning_.tune(setup);
      if (loop_.given()) {
        gains.speed_gain = given_.speed_gain;
        gains.integral_gain = given_.integral_gain;
      }
      loop_.set_gains(gains);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::invalid(error.what());
    }
  }
  [[nodiscard]] std::size_t state_size() const noexcept override { return SpeedLoop::state_size; }
  [[nodiscard]] bool uses_bit_speed() const noexcept override { return loop_.reads_bit(); }
  [[nodiscard]] double downhole_delay() const noexcept override { return loop_.delay(); }
  Status initialise(std::size_t samples, const double* steady_torque, double* state) const noexcept override {
    loop_.initialise(samples, steady_torque, state);
    return Status::ok();
  }
  Status control(const ControllerBlock& block) const noexcept override {
    loop_.control(block);
    return Status::ok();
  }
  [[nodiscard]] std::vector<std::pair<std::string, double>> gains() const override { return loop_.report(); }

 private:
  SpeedLoop loop_;
  Tuning tuning_;
  SpeedLoopGains given_ = loop_.gains();  // the written gains (tuning = given), kept before configure() replaces them
};

}  // namespace drillsim::control
