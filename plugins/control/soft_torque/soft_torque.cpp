// Controller `soft_torque`: the soft torque rotary system (Jansen & van den Steen 1995, J. Sound Vib. 179(4)): the
// stiff PI speed loop of pi_speed with the surface torque fed back into its speed reference through a high-pass
// filter, Omega_ref = Omega_set - h (T_s - L), so the top drive gives way to torque swings at the string's first
// mode while keeping its mean speed. Tuning (tuning = "model"): the top acts as a damper of d = 1 / h on the string;
// for the lumped string (inertia J below a spring k, omega_1 = sqrt(k / J)) with the top as a pure damper the mode
// s^2 + (k / d) s + omega_1^2 = 0 is critically damped at d = J omega_1 / 2, which this rule takes; the filter's
// corner is omega_1 / `corner_ratio` (tau = corner_ratio / omega_1). Where the paper's own rule differs could not be
// checked (docs/control.md).
#include "engines/control/speed_loop.hpp"

namespace {

struct SoftTorqueTuning {
  static void add_parameters(drillsim::Schema& s) {
    s.push_back(drillsim::real("corner_ratio", "1", "first mode / the torque filter's corner frequency")
                    .above(1.0)
                    .otherwise(5.0));
  }
  explicit SoftTorqueTuning(const drillsim::ParameterSet& p) : corner_ratio_(p.real("corner_ratio")) {}
  [[nodiscard]] drillsim::control::SpeedLoopGains tune(const drillsim::ControllerSetup& s) const {
    drillsim::control::SpeedLoopGains g = drillsim::control::SpeedLoop::stiff(s);
    g.torque_compliance = 2.0 / (s.string_inertia * s.first_mode_frequency);
    g.filter_time = corner_ratio_ / s.first_mode_frequency;
    return g;
  }
  double corner_ratio_;
};

using SoftTorque = drillsim::control::SpeedLoopController<SoftTorqueTuning>;

}  // namespace

DRILLSIM_EXPORT_PLUGIN(SoftTorque, "soft_torque", "1.0.0",
                       "soft torque rotary system: torque feedback over a stiff PI speed loop")
