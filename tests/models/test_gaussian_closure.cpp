// [models] The stationary Gaussian closure of any contract model (engines/model/gaussian_closure.hpp) against
// values derived independently: the Duffing closure's closed form (docs/benchmarks.md, section 1), the Lyapunov
// covariance of a linear model (nothing to linearise: one iteration), the Ornstein-Uhlenbeck friction-free rotor,
// and the friction equation's closure equations solved here by bisection with an independent quadrature.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <string>

#include "engines/model/gaussian_closure.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;
constexpr double closure_pi = 3.141592653589793238462643383279502884;

}  // namespace

TEST_CASE("Gaussian closure: Duffing against its closed form, with a mean force", "[models]") {
  auto duffing = make_plugin<drillsim::ElementModel>("nonlinear_oscillator",
                                                     {{"stiffness", 1.0}, {"damping", 0.5}, {"cubic_stiffness", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*duffing, nullptr, system));
  mc::ClosureResult g;
  REQUIRE(mc::gaussian_closure(system, 0.08, 0.0, {}, g));
  const double a = closure_pi * 0.08 / 0.5;
  const double closed = (-1.0 + std::sqrt(1.0 + 12.0 * a)) / 6.0;  // sigma^2 = a / (k + 3 eps sigma^2)
  CHECK(closed == Approx(0.275294).margin(5e-7));
  CHECK(g.converged);
  CHECK(g.covariance(0, 0) == Approx(closed).epsilon(1e-11));
  CHECK(g.covariance(1, 1) == Approx(a).epsilon(1e-12));  // E[v^2] = pi S0 / (c m), untouched by the spring
  CHECK(g.equivalent_stiffness(0, 0) == Approx(3.0 * closed).epsilon(1e-11));
  CHECK(g.mean(0) == Approx(0.0).margin(1e-14));
  CHECK(g.force_dimensions == 1);  // eps x^3 depends on x only
  CHECK(g.warnings.size() == 1);   // K_eq / K = 0.83: strongly nonlinear

  // A mean force mu: k m + eps E[x^3] = mu, E[x^3] = m^3 + 3 m s2, and s2 = a / (k + 3 eps (m^2 + s2)).
  const double mu = 0.4;
  REQUIRE(mc::gaussian_closure(system, 0.08, mu, {}, g));
  const double m = g.mean(0), s2 = g.covariance(0, 0);
  CHECK(m + m * m * m + 3.0 * m * s2 == Approx(mu).epsilon(1e-11));
  CHECK(s2 * (1.0 + 3.0 * (m * m + s2)) == Approx(a).epsilon(1e-11));
}

TEST_CASE("Gaussian closure: a linear model is its Lyapunov covariance after one iteration", "[models]") {
  auto oscillator = make_plugin<drillsim::ElementModel>(
      "linear_oscillator", {{"mass", 1.0}, {"natural_frequency", 2.0 * closure_pi}, {"damping_ratio", 0.05}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*oscillator, nullptr, system));
  mc::ClosureResult g;
  REQUIRE(mc::gaussian_closure(system, 0.01, 0.0, {}, g));
  mc::StationaryReference exact;
  REQUIRE(mc::lyapunov_reference(system, 0, 0.01, 0.0, exact));
  CHECK(g.iterations == 1);
  CHECK(g.covariance(0, 0) == Approx(exact.displacement.second_moment).epsilon(1e-13));
  CHECK(g.covariance(1, 1) == Approx(exact.rate.second_moment).epsilon(1e-13));
  CHECK(g.warnings.empty());
}

TEST_CASE("Gaussian closure: the friction equation's closure equations, solved independently", "[models]") {
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  // Without friction: Ornstein-Uhlenbeck, mean T0 / c, variance pi S0 / (J c).
  auto free_rotor = make_plugin<drillsim::ElementModel>(
      "rigid_rotor", {{"inertia", 2.0}, {"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 0.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*free_rotor, friction.get(), system));
  mc::ClosureResult g;
  REQUIRE(mc::gaussian_closure(system, 0.01, 0.0, {}, g));
  CHECK(g.mean(0) == Approx(0.5).epsilon(1e-12));
  CHECK(g.covariance(0, 0) == Approx(closure_pi * 0.01 / (2.0 * 0.5)).epsilon(1e-12));

  // With friction h(w) = mu(|w|) sgn(w), mu = 0.21 + 0.09 e^-|w|, J = F_N r = 1, c = 0.5, T0 = 0.25, S0 = 0.01:
  //   c m + E[h] = T0,   s2 = pi S0 / (J (c + E[h'])),  E[h'] = E[(w - m) h] / s2  (Stein).
  // For w ~ N(m, s2), E[h] and E[(w - m) h] in closed form: with Phi, phi the normal cdf and pdf, t = m / s,
  //   E[sgn w] = 2 Phi(t) - 1,  E[(w - m) sgn w] = 2 s phi(t),
  //   E[e^-|w| sgn w] = e^{-m + s2/2} Phi(t - s) - e^{m + s2/2} Phi(-t - s), and
  //   E[(w - m) e^-|w| sgn w] = s2 d/dm E[e^-|w| sgn w] (Stein again) - here by a central difference.
  auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * closure_pi); };
  auto e_exp = [&](double m, double s2) {
    const double s = std::sqrt(s2), t = m / s;
    return std::exp(-m + 0.5 * s2) * Phi(t - s) - std::exp(m + 0.5 * s2) * Phi(-t - s);
  };
  auto moments = [&](double m, double s2, double& mean_force, double& slope) {
    const double s = std::sqrt(s2), t = m / s, h = 1e-6;
    mean_force = 0.21 * (2.0 * Phi(t) - 1.0) + 0.09 * e_exp(m, s2);
    slope = 0.21 * 2.0 * phi(t) / s + 0.09 * (e_exp(m + h, s2) - e_exp(m - h, s2)) / (2.0 * h);
  };
  double m = 0.0, s2 = closure_pi * 0.01 / 0.5;
  for (int it = 0; it < 200; ++it) {  // fixed point: bisection on m for the mean, then s2 from the slope
    double low = -1.0, high = 1.0;
    for (int k = 0; k < 200; ++k) {
      double f, d;
      moments(0.5 * (low + high), s2, f, d);
      (0.5 * 0.5 * (low + high) + f > 0.25 ? high : low) = 0.5 * (low + high);
    }
    m = 0.5 * (low + high);
    double f, d;
    moments(m, s2, f, d);
    s2 = closure_pi * 0.01 / (0.5 + d);
  }
  auto rotor = make_plugin<drillsim::ElementModel>("rigid_rotor",
                                                   {{"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 1.0}});
  REQUIRE(mc::make_system(*rotor, friction.get(), system));
  REQUIRE(mc::gaussian_closure(system, 0.01, 0.0, {}, g));
  CHECK(g.mean(0) == Approx(m).epsilon(1e-7));
  CHECK(g.covariance(0, 0) == Approx(s2).epsilon(1e-7));
  CHECK(g.warnings.size() == 1);  // a friction contact: the closure is poor
  // ... and poor it is: the exact E[w^2] is 0.0442749 (docs/benchmarks.md, section 2), the closure's 12 % lower.
  mc::StationaryReference exact;
  REQUIRE(mc::fokker_planck_reference(system, 0.01, 0.0, exact));
  const double second = g.covariance(0, 0) + g.mean(0) * g.mean(0);
  INFO("closure E[w^2] = " << second << ", exact " << exact.rate.second_moment);
  CHECK(second / exact.rate.second_moment - 1.0 < -0.1);
}

TEST_CASE("Gaussian closure refuses what it cannot run", "[models]") {
  // A softening spring past its barrier: the equivalent stiffness goes negative.
  auto soft = make_plugin<drillsim::ElementModel>("nonlinear_oscillator",
                                                  {{"stiffness", 1.0}, {"damping", 0.5}, {"cubic_stiffness", -1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*soft, nullptr, system));
  mc::ClosureResult g;
  const drillsim::Status softened = mc::gaussian_closure(system, 0.08, 0.0, {}, g);
  CHECK_FALSE(softened);
  CHECK_THAT(softened.message(), Catch::Matchers::Contains("unstable"));
  // No spring on a second-order DOF: the linear part has no stable start.
  auto free_mass = make_plugin<drillsim::ElementModel>(
      "nonlinear_oscillator", {{"stiffness", 0.0}, {"damping", 0.5}, {"cubic_stiffness", 1.0}});
  REQUIRE(mc::make_system(*free_mass, nullptr, system));
  CHECK_FALSE(mc::gaussian_closure(system, 0.08, 0.0, {}, g));
}
