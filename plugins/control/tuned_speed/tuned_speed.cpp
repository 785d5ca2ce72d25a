// Controller `tuned_speed`: a SoftSpeed-type PI speed loop (Kyllingstad & Nessjoen 2009, SPE/IADC 119660, "A new
// stick-slip prevention system"): the integral gain cancels the drive's inertia at the stick-slip frequency,
// ki = J_t omega_s^2, so the drive's impedance J_t i omega + kp + ki / (i omega) is the real kp there and the top
// absorbs the torsional wave instead of reflecting it; kp is the damping the drive then offers. Here omega_s is the
// string's first torsional mode with the top clamped, omega_1, and kp = the string's characteristic impedance
// (ControllerSetup::pipe_impedance: sqrt(k J) of the string below the top) times `impedance_fraction`. The
// published rule's choice of that fraction could not be checked (docs/control.md).
#include "engines/control/speed_loop.hpp"

namespace {

struct SoftSpeedTuning {
  static void add_parameters(drillsim::Schema& s) {
    s.push_back(drillsim::real("impedance_fraction", "1", "kp as a fraction of the string's impedance (tuning = model)")
                    .above(0.0)
                    .otherwise(1.0));
  }
  explicit SoftSpeedTuning(const drillsim::ParameterSet& p) : fraction_(p.real("impedance_fraction")) {}
  [[nodiscard]] drillsim::control::SpeedLoopGains tune(const drillsim::ControllerSetup& s) const {
    if (!(s.pipe_impedance > 0.0))
      throw std::invalid_argument("tuned_speed needs the string's impedance from the model");
    const double omega = s.first_mode_frequency;
    return {fraction_ * s.pipe_impedance, s.drive_inertia * omega * omega, 0.0, 0.0};
  }
  double fraction_;
};

using TunedSpeed = drillsim::control::SpeedLoopController<SoftSpeedTuning>;

}  // namespace

DRILLSIM_EXPORT_PLUGIN(TunedSpeed, "tuned_speed", "1.0.0",
                       "SoftSpeed-type PI speed loop tuned to the string's first torsional mode")
