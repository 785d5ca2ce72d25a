// Element model `nonlinear_oscillator`: one DOF with polynomial stiffness and damping,
//   m x'' + c x' + k x + eps x^3 + mu (x^2 - a^2) x' = f(t)
// the Duffing oscillator (cubic stiffness eps; Duffing 1918; its exact stationary density under white noise: Caughey
// 1963, also Lin & Cai, Probabilistic Structural Dynamics, 1995) plus a Van der Pol damping term (van der Pol 1926: mu
// (x^2 - a^2) x', negative damping inside |x| < a; a = 1 m gives the textbook mu (x^2 - 1) x'). The linear part (m, c,
// k) goes to assemble(), the rest is the nonlinear internal force f(x, x'):
//   f = eps x^3 + mu (x^2 - a^2) x',  df/dx = 3 eps x^2 + 2 mu x x',  df/dx' = mu (x^2 - a^2).
// Under white noise of two-sided density S0 with mu = 0 the stationary density is
//   p(x, v) ~ exp(-(c / (pi S0)) (m v^2 / 2 + k x^2 / 2 + eps x^4 / 4))       (docs/benchmarks.md)
#include <cmath>
#include <drillsim/sdk.hpp>

namespace {

class NonlinearOscillator final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        real("mass", "kg", "m").above(0.0).otherwise(1.0),
        real("stiffness", "N/m", "k, the linear spring").at_least(0.0),
        real("damping", "N s/m", "c, the linear viscous damping").at_least(0.0),
        real("cubic_stiffness", "N/m^3", "eps of the Duffing term eps x^3; negative softens").otherwise(0.0),
        real("van_der_pol", "N s/m^3", "mu of the Van der Pol term mu (x^2 - a^2) x'").otherwise(0.0),
        real("van_der_pol_amplitude", "m", "a of mu (x^2 - a^2) x' (1 m: the textbook mu (x^2 - 1) x')")
            .above(0.0)
            .otherwise(1.0),
    };
  }

  explicit NonlinearOscillator(const drillsim::ParameterSet& p)
      : mass_(p.real("mass")),
        stiffness_(p.real("stiffness")),
        damping_(p.real("damping")),
        cubic_(p.real("cubic_stiffness")),
        van_der_pol_(p.real("van_der_pol")),
        amplitude_(p.real("van_der_pol_amplitude")) {}

  std::size_t dof_count() const noexcept override { return 1; }
  std::size_t half_bandwidth() const noexcept override { return 0; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = mass_;
    damping[0] = damping_;
    stiffness[0] = stiffness_;
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    return role == "excitation" || role == "response" ? 0 : -1;
  }
  std::vector<drillsim::DofInfo> dofs() const override { return {{"x", "m", {"excitation", "response"}}}; }

  bool has_nonlinear_force() const noexcept override { return cubic_ != 0.0 || van_der_pol_ != 0.0; }

  drillsim::Status nonlinear_force(const drillsim::ForceBlock& b) const noexcept override {
    const double a2 = amplitude_ * amplitude_;
    for (std::size_t s = 0; s < b.samples; ++s) {
      const double x = b.displacement[s], v = b.velocity[s];
      b.force[s] = cubic_ * x * x * x + van_der_pol_ * (x * x - a2) * v;
      if (b.displacement_jacobian != nullptr)
        b.displacement_jacobian[s] = 3.0 * cubic_ * x * x + 2.0 * van_der_pol_ * x * v;
      if (b.velocity_jacobian != nullptr) b.velocity_jacobian[s] = van_der_pol_ * (x * x - a2);
    }
    return drillsim::Status::ok();
  }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    if (stiffness_ > 0.0) point.time_scale = std::sqrt(mass_ / stiffness_);  // 1 / omega_n, s
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    return {{"natural_frequency_rad_s", std::sqrt(stiffness_ / mass_)},
            {"damping_ratio", damping_ / (2.0 * std::sqrt(stiffness_ * mass_))}};
  }

 private:
  double mass_, stiffness_, damping_, cubic_, van_der_pol_, amplitude_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(NonlinearOscillator, "nonlinear_oscillator", "1.0.0",
                       "one DOF m x'' + c x' + k x + eps x^3 + mu (x^2 - a^2) x' = f (Duffing, Van der Pol)")
