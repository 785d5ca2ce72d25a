// Controller `impedance_matching`: a Z-Torque-type top drive (Dwars 2015, SPE/IADC-173037-MS, "Recent advances in
// soft torque rotary systems"): the top drive made to look like an infinitely long continuation of the pipe, i.e. a
// damper whose impedance equals the pipe's characteristic impedance Z = sqrt(k J) (for a uniform pipe
// sqrt(G I_p rho I_p), the same number), so a torsional wave arriving at the surface is absorbed, not reflected. It is
// built as soft_torque's structure, Omega_ref = Omega_set - (T_s - L) / Z over the stiff speed loop, with Z from the
// model (ControllerSetup::pipe_impedance) or written (`impedance`). Which filter and inner loop the Z-Torque product
// uses could not be checked (docs/control.md).
#include "engines/control/speed_loop.hpp"

namespace {

struct ImpedanceTuning {
  static void add_parameters(drillsim::Schema& s) {
    s.push_back(drillsim::real("impedance", "N m s/rad", "Z to match; 0: the string's impedance from the model")
                    .at_least(0.0)
                    .otherwise(0.0));
    s.push_back(drillsim::real("corner_ratio", "1", "first mode / the torque filter's corner frequency")
                    .above(1.0)
                    .otherwise(5.0));
  }
  explicit ImpedanceTuning(const drillsim::ParameterSet& p)
      : impedance_(p.real("impedance")), corner_ratio_(p.real("corner_ratio")) {}
  [[nodiscard]] drillsim::control::SpeedLoopGains tune(const drillsim::ControllerSetup& s) const {
    const double z = impedance_ > 0.0 ? impedance_ : s.pipe_impedance;
    if (!(z > 0.0)) throw std::invalid_argument("impedance_matching needs the string's impedance from the model");
    drillsim::control::SpeedLoopGains g = drillsim::control::SpeedLoop::stiff(s);
    g.torque_compliance = 1.0 / z;
    g.filter_time = corner_ratio_ / s.first_mode_frequency;
    return g;
  }
  double impedance_, corner_ratio_;
};

using ImpedanceMatching = drillsim::control::SpeedLoopController<ImpedanceTuning>;

}  // namespace

DRILLSIM_EXPORT_PLUGIN(ImpedanceMatching, "impedance_matching", "1.0.0",
                       "Z-Torque-type top drive: impedance matched to the drill pipe's")
