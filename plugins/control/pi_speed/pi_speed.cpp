// Controller `pi_speed`: the stiff PI speed loop of a conventional top drive, the case that lets stick-slip grow
// (the drive holds its speed, so the top reflects the string's torsional waves: Jansen & van den Steen 1995,
// J. Sound Vib. 179(4), section 2). Tuning (tuning = "model", this project's choice, not a published rule): closed-loop
// bandwidth 5 omega_1 on the drive inertia, critically damped: kp = 10 omega_1 J_t, ki = 25 omega_1^2 J_t.
#include "engines/control/speed_loop.hpp"

namespace {

struct StiffTuning {
  static void add_parameters(drillsim::Schema&) {}
  explicit StiffTuning(const drillsim::ParameterSet&) {}
  [[nodiscard]] drillsim::control::SpeedLoopGains tune(const drillsim::ControllerSetup& s) const {
    return drillsim::control::SpeedLoop::stiff(s);
  }
};

using PiSpeed = drillsim::control::SpeedLoopController<StiffTuning>;

}  // namespace

DRILLSIM_EXPORT_PLUGIN(PiSpeed, "pi_speed", "1.0.0", "stiff PI speed loop of the top drive (stick-slip grows)")
