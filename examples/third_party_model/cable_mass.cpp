// Element model `cable_mass`, written outside drillsim against its installed SDK: a mass m at the middle of a
// cable of half-span L held at a constant tension T (its ends run over pulleys to hanging weights), moving
// transversely by x, with viscous damping c and a random transverse force xi(t):
//   m x'' + c x' + 2 T x / sqrt(L^2 + x^2) = xi(t)
// (each half of the cable pulls with T along its own direction, whose transverse part is T x / sqrt(L^2 + x^2);
// e.g. Timoshenko, Young & Weaver, Vibration Problems in Engineering, 1974, the string-mass system). The spring
// is linear for |x| << L, stiffness k = 2 T / L, and softens until it saturates at 2 T: its potential
// U(x) = 2 T (sqrt(L^2 + x^2) - L) grows only linearly, so large excursions are far likelier than for the linear
// spring. Under white noise of two-sided density S0 the exact stationary density is (README.md)
//   p(x, v) ~ exp(-(c / (pi S0)) (m v^2 / 2 + U(x))),   E[x^2] = L^2 K_2(a) / (a K_1(a)),  a = 2 c T L / (pi S0),
// with K_n the modified Bessel functions of the second kind.
//
// The drillsim contract (docs/plugins.md, "Write an element model"): the linear part M, C, K goes to assemble()
// and the rest of the internal force to nonlinear_force(). Here K is the small-amplitude stiffness 2 T / L, the
// largest tangent stiffness the spring has, so the solvers' stability check on the linear part bounds the true one.
#include <cmath>
#include <drillsim/sdk.hpp>

namespace {

class CableMass final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        real("mass", "kg", "m, the mass at the middle of the cable").above(0.0),
        real("tension", "N", "T, the constant cable tension (set by the hanging weights)").above(0.0),
        real("half_span", "m", "L, the distance from the mass to each support").above(0.0),
        real("damping", "N s/m", "c, the viscous damping of the transverse motion").at_least(0.0),
    };
  }

  explicit CableMass(const drillsim::ParameterSet& p)
      : mass_(p.real("mass")),
        tension_(p.real("tension")),
        half_span_(p.real("half_span")),
        damping_(p.real("damping")) {}

  std::size_t dof_count() const noexcept override { return 1; }
  std::size_t half_bandwidth() const noexcept override { return 0; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    mass[0] = mass_;
    damping[0] = damping_;
    stiffness[0] = linear_stiffness();
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    return role == "excitation" || role == "response" ? 0 : -1;
  }
  std::vector<drillsim::DofInfo> dofs() const override { return {{"x", "m", {"excitation", "response"}}}; }

  bool has_nonlinear_force() const noexcept override { return true; }

  // f(x) = 2 T x / sqrt(L^2 + x^2) - k x: the cable's force beyond the linear part (never positive work: it
  // softens), and df/dx = 2 T L^2 / (L^2 + x^2)^(3/2) - k.
  drillsim::Status nonlinear_force(const drillsim::ForceBlock& b) const noexcept override {
    const double k = linear_stiffness(), L2 = half_span_ * half_span_, twice_tension = 2.0 * tension_;
    for (std::size_t s = 0; s < b.samples; ++s) {
      const double x = b.displacement[s], r2 = L2 + x * x, r = std::sqrt(r2);
      b.force[s] = twice_tension * x / r - k * x;
      if (b.displacement_jacobian != nullptr) b.displacement_jacobian[s] = twice_tension * L2 / (r2 * r) - k;
      if (b.velocity_jacobian != nullptr) b.velocity_jacobian[s] = 0.0;
    }
    return drillsim::Status::ok();
  }

  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    point.time_scale = std::sqrt(mass_ / linear_stiffness());  // 1 / omega_n of the small oscillations, s
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    return {{"linear_stiffness_N_per_m", linear_stiffness()},
            {"saturation_force_N", 2.0 * tension_},
            {"natural_frequency_rad_s", std::sqrt(linear_stiffness() / mass_)}};
  }

 private:
  double linear_stiffness() const noexcept { return 2.0 * tension_ / half_span_; }

  double mass_, tension_, half_span_, damping_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(CableMass, "cable_mass", "1.0.0",
                       "mass on a cable at constant tension: m x'' + c x' + 2 T x / sqrt(L^2 + x^2) = f (softening)")
