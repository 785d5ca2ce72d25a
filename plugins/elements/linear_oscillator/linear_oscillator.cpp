// Element model `linear_oscillator`: m x'' + c x' + k x = f(t), one DOF.
// The quickstart's model: under white noise its stationary variance is known exactly,
// var(x) = pi S0 / (c k) for force noise of two-sided density S0 (shared notes, "exact results").
#include <cmath>
#include <drillsim/sdk.hpp>

namespace {

class LinearOscillator final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("mass", "kg", "mass m").above(0.0).otherwise(1.0),
        drillsim::real("natural_frequency", "rad/s", "undamped natural frequency omega_n = sqrt(k/m)").above(0.0),
        drillsim::real("damping_ratio", "1", "damping ratio zeta = c / (2 m omega_n)").above(0.0),
    };
  }

  explicit LinearOscillator(const drillsim::ParameterSet& p)
      : mass_(p.real("mass")), omega_(p.real("natural_frequency")), zeta_(p.real("damping_ratio")) {}

  std::size_t dof_count() const noexcept override { return 1; }
  std::size_t half_bandwidth() const noexcept override { return 0; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = mass_;
    damping[0] = 2.0 * zeta_ * mass_ * omega_;
    stiffness[0] = mass_ * omega_ * omega_;
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    return role == "excitation" || role == "response" ? 0 : -1;
  }

  std::vector<drillsim::DofInfo> dofs() const override { return {{"x", "m", {"excitation", "response"}}}; }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    point.time_scale = 1.0 / omega_;  // s
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    return {{"stiffness_N_per_m", mass_ * omega_ * omega_}, {"damping_N_s_per_m", 2.0 * zeta_ * mass_ * omega_}};
  }

 private:
  double mass_, omega_, zeta_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(LinearOscillator, "linear_oscillator", "1.0.0",
                       "single-DOF linear oscillator m x'' + c x' + k x = f")
