// [models] The shared model engine of monte_carlo and linear_covariance (engines/model): the
// exact stationary references against values computed independently (Simpson quadrature in docs/benchmarks.md,
// closed forms), the schemes' stability limits against their textbook values, and the rates against the equation.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <map>
#include <string>
#include <vector>

#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;
constexpr double pi = 3.141592653589793238462643383279502884;

}  // namespace

TEST_CASE("Fokker-Planck reference: Duffing E[x^2], E[v^2] and the linear limit", "[models]") {
  auto duffing = make_plugin<drillsim::ElementModel>("nonlinear_oscillator",
                                                     {{"stiffness", 1.0}, {"damping", 0.5}, {"cubic_stiffness", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*duffing, nullptr, system));
  mc::StationaryReference exact;
  REQUIRE(mc::fokker_planck_reference(system, 0.08, 0.0, exact));
  REQUIRE(exact.has_displacement);
  // docs/benchmarks.md: Simpson's rule on 40000 cells of [-8, 8], written independently (Python).
  CHECK(exact.displacement.second_moment == Approx(0.2907059920946445).epsilon(1e-8));
  CHECK(exact.displacement.mean == Approx(0.0).margin(1e-12));
  CHECK(exact.displacement.negative_probability == Approx(0.5).epsilon(1e-10));
  CHECK(exact.rate.second_moment == Approx(pi * 0.08 / 0.5).epsilon(1e-14));

  auto linear = make_plugin<drillsim::ElementModel>("nonlinear_oscillator", {{"stiffness", 4.0}, {"damping", 0.3}});
  REQUIRE(mc::make_system(*linear, nullptr, system));
  REQUIRE(mc::fokker_planck_reference(system, 0.02, 0.0, exact));
  CHECK(exact.displacement.second_moment == Approx(pi * 0.02 / (0.3 * 4.0)).epsilon(1e-8));
  // A constant mean force shifts the mean by mu / k and leaves the variance.
  REQUIRE(mc::fokker_planck_reference(system, 0.02, 0.6, exact));
  CHECK(exact.displacement.mean == Approx(0.15).epsilon(1e-8));
  CHECK(exact.displacement.second_moment - 0.15 * 0.15 == Approx(pi * 0.02 / (0.3 * 4.0)).epsilon(1e-7));

  auto van_der_pol = make_plugin<drillsim::ElementModel>("nonlinear_oscillator",
                                                         {{"stiffness", 1.0}, {"damping", 0.5}, {"van_der_pol", 0.2}});
  REQUIRE(mc::make_system(*van_der_pol, nullptr, system));
  const drillsim::Status refused = mc::fokker_planck_reference(system, 0.08, 0.0, exact);
  CHECK_FALSE(refused);
  CHECK_THAT(refused.message(), Catch::Matchers::Contains("depends on the velocity"));
}

TEST_CASE("Fokker-Planck reference: the friction equation's E[w] and P(w < 0)", "[models]") {
  auto rotor = make_plugin<drillsim::ElementModel>("rigid_rotor",
                                                   {{"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 1.0}});
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*rotor, friction.get(), system));
  mc::StationaryReference exact;
  REQUIRE(mc::fokker_planck_reference(system, 0.01, 0.0, exact));
  CHECK_FALSE(exact.has_displacement);
  // docs/benchmarks.md: Simpson's rule on [-3, 0] and [0, 3], 20000 cells each (Python).
  CHECK(exact.rate.mean == Approx(0.1376281855013516).epsilon(1e-7));
  CHECK(exact.rate.second_moment == Approx(0.04427486613989374).epsilon(1e-7));
  CHECK(exact.rate.negative_probability == Approx(0.18018495140869875).epsilon(1e-7));

  // Without friction the friction equation is Ornstein-Uhlenbeck: mean T0 / c, variance pi S0 / (J c).
  auto free_rotor = make_plugin<drillsim::ElementModel>(
      "rigid_rotor", {{"inertia", 2.0}, {"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 0.0}});
  REQUIRE(mc::make_system(*free_rotor, friction.get(), system));
  REQUIRE(mc::fokker_planck_reference(system, 0.01, 0.0, exact));
  CHECK(exact.rate.mean == Approx(0.5).epsilon(1e-8));
  CHECK(exact.rate.second_moment - 0.25 == Approx(pi * 0.01 / (2.0 * 0.5)).epsilon(1e-7));
}

TEST_CASE("Lyapunov reference and the schemes' stability limits", "[models]") {
  const double omega = 2.0 * pi, zeta = 0.05, S0 = 0.01;
  auto oscillator =
      make_plugin<drillsim::ElementModel>("linear_oscillator", {{"natural_frequency", omega}, {"damping_ratio", zeta}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*oscillator, nullptr, system));
  mc::StationaryReference exact;
  REQUIRE(mc::lyapunov_reference(system, 0, S0, 0.0, exact));
  const double c = 2.0 * zeta * omega, k = omega * omega;
  CHECK(exact.displacement.second_moment == Approx(pi * S0 / (c * k)).epsilon(1e-10));
  CHECK(exact.rate.second_moment == Approx(pi * S0 / c).epsilon(1e-10));
  CHECK(exact.displacement.negative_probability == Approx(0.5).epsilon(1e-12));

  // Semi-implicit Euler on an undamped oscillator: stable up to omega dt = 2.
  auto undamped = make_plugin<drillsim::ElementModel>("nonlinear_oscillator", {{"stiffness", 4.0}, {"damping", 0.0}});
  REQUIRE(mc::make_system(*undamped, nullptr, system));
  CHECK(mc::largest_stable_step(system, mc::Scheme::euler_maruyama, 0.01) == Approx(1.0).epsilon(1e-6));
  // Heun on an undamped oscillator: |1 + i w + (i w)^2 / 2|^2 = 1 + w^4 / 4 > 1 for every w = omega dt > 0
  // (the limit found is where w^4 / 8 reaches the 1e-12 tolerance: omega dt ~ 1.7e-3).
  CHECK(mc::step_map_radius(system, mc::Scheme::heun, 0.01) == Approx(std::sqrt(1.0 + std::pow(0.02, 4) / 4.0)));
  CHECK(mc::largest_stable_step(system, mc::Scheme::heun, 0.01) < 1e-3);
  // Heun on the first-order decay w' = -(c / J) w: stable up to (c / J) dt = 2.
  auto rotor = make_plugin<drillsim::ElementModel>("rigid_rotor", {{"damping", 4.0}, {"normal_force", 0.0}});
  auto coulomb = make_plugin<drillsim::FrictionLaw>("coulomb", {});
  REQUIRE(mc::make_system(*rotor, coulomb.get(), system));
  CHECK(mc::largest_stable_step(system, mc::Scheme::heun, 0.01) == Approx(0.5).epsilon(1e-6));
  CHECK(mc::largest_stable_step(system, mc::Scheme::euler_maruyama, 0.01) == Approx(0.5).epsilon(1e-6));
}

TEST_CASE("the engine's rates are the model's equation, the drives and the contacts included", "[models]") {
  const std::map<std::string, drillsim::Value> given = {
      {"top_inertia", 4.0}, {"bha_inertia", 2.0},    {"stiffness", 10.0}, {"damping", 1.0},
      {"bha_damping", 0.5}, {"weight_on_bit", 50.0}, {"bit_radius", 0.1}, {"top_speed", 3.0}};
  auto pendulum = make_plugin<drillsim::ElementModel>("two_inertia_pendulum", given);
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.2}, {"decay", 2.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*pendulum, friction.get(), system));
  CHECK(system.driven_dofs == std::vector<std::size_t>{0});
  // Two samples, SoA: q = [q_top(s0), q_top(s1), q_bit(s0), q_bit(s1)].
  const std::vector<double> q = {0.3, 0.0, 0.1, -0.2}, v = {3.0, 3.0, 2.5, -0.4}, xi = {0.7, -1.1};
  std::vector<double> a(4);
  mc::Workspace work;
  REQUIRE(mc::rates(system, 2, 0.0, q.data(), v.data(), xi.data(), a.data(), work));
  for (std::size_t s = 0; s < 2; ++s) {
    const double qt = q[s], qb = q[2 + s], vt = v[s], vb = v[2 + s];
    const double mu = 0.2 + 0.1 * std::exp(-2.0 * std::abs(vb));
    const double torque = -10.0 * (qb - qt) - 1.0 * (vb - vt) - 0.5 * vb - 50.0 * 0.1 * mu * (vb > 0 ? 1.0 : -1.0);
    CHECK(a[s] == 0.0);  // the top turns at the prescribed speed
    CHECK(a[2 + s] == Approx((torque + xi[s]) / 2.0).epsilon(1e-13));
  }
  std::vector<double> q0(4), v0(4);
  mc::start_at_rest(system, 2, q0.data(), v0.data());
  CHECK(v0 == std::vector<double>{3.0, 3.0, 0.0, 0.0});

  // A friction contact without a [friction] law is refused.
  const drillsim::Status refused = mc::make_system(*pendulum, nullptr, system);
  CHECK_FALSE(refused);
  CHECK_THAT(refused.message(), Catch::Matchers::Contains("no [friction] law"));
}
