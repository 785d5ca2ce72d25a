// [models] The transient Gaussian closure (engines/model/gaussian_closure.hpp, gaussian_closure_transient) against
// values derived here independently: a linear oscillator from rest against its exact transient covariance in
// closed form (the response to white noise of the underdamped oscillator, Caughey & Stumpf 1961; written out below,
// not through the engine's Van Loan), the Ornstein-Uhlenbeck rotor from a given rate, and the Duffing oscillator's
// march reaching the stationary closure's fixed point.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>

#include "engines/model/gaussian_closure.hpp"
#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;
constexpr double transient_pi = 3.141592653589793238462643383279502884;

/// Exact covariance of m x'' + c x' + k x = xi from rest, E[xi xi'] = 2 pi S0 delta, underdamped: with
/// w = sqrt(k / m), z = c / (2 m w), wd = w sqrt(1 - z^2), h(t) = e^{-z w t} sin(wd t) / (m wd) the impulse response,
/// var x(t) = 2 pi S0 int_0^t h^2, cov(x, v) = 2 pi S0 int_0^t h h' = pi S0 h(t)^2, var v = 2 pi S0 int_0^t h'^2.
/// The integrals in closed form (Lin 1967, Probabilistic Theory of Structural Dynamics, eq 5.46):
///   var x = pi S0 / (c k) [1 - e^{-2 z w t} (wd^2 + 2 (z w)^2 sin^2(wd t) + z w wd sin(2 wd t)) / wd^2]
///   var v = pi S0 / (c m) [1 - e^{-2 z w t} (wd^2 + 2 (z w)^2 sin^2(wd t) - z w wd sin(2 wd t)) / wd^2]
struct ExactTransient {
  double var_x, cov_xv, var_v;
};
ExactTransient oscillator_from_rest(double m, double c, double k, double S0, double t) {
  const double w = std::sqrt(k / m), z = c / (2.0 * m * w), wd = w * std::sqrt(1.0 - z * z), a = z * w;
  const double decay = std::exp(-2.0 * a * t), s = std::sin(wd * t), s2 = std::sin(2.0 * wd * t);
  const double h = std::exp(-a * t) * s / (m * wd);
  ExactTransient e;
  e.var_x = transient_pi * S0 / (c * k) * (1.0 - decay * (wd * wd + 2.0 * a * a * s * s + a * wd * s2) / (wd * wd));
  e.var_v = transient_pi * S0 / (c * m) * (1.0 - decay * (wd * wd + 2.0 * a * a * s * s - a * wd * s2) / (wd * wd));
  e.cov_xv = transient_pi * S0 * h * h;
  return e;
}

}  // namespace

TEST_CASE("Transient closure: a linear oscillator from rest is its exact transient covariance", "[models]") {
  const double m = 2.0, k = 8.0, c = 0.4, S0 = 0.01;  // w = 2 rad/s, z = 0.05
  auto oscillator = make_plugin<drillsim::ElementModel>(
      "linear_oscillator", {{"mass", m}, {"natural_frequency", 2.0}, {"damping_ratio", 0.05}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*oscillator, nullptr, system));
  REQUIRE(system.stiffness(0, 0) == Approx(k).epsilon(1e-14));
  REQUIRE(system.damping(0, 0) == Approx(c).epsilon(1e-14));
  mc::TransientPlan plan;
  plan.step = 1e-3;
  plan.record_steps = {250, 1000, 2500, 10000, 40000};  // 0.25 s to 40 s (four decay times 1 / (z w) = 10 s)
  plan.start_mean = Eigen::VectorXd::Zero(2);
  plan.start_covariance = Eigen::MatrixXd::Zero(2, 2);
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, S0, 0.0, {}, plan, out));
  REQUIRE(out.size() == plan.record_steps.size());
  for (const mc::TransientMoments& moments : out) {
    const ExactTransient e = oscillator_from_rest(m, c, k, S0, moments.time);
    INFO("t = " << moments.time);
    // RK4 at w h = 2e-3: its global error ~ (w h)^4 w t, far below the 1e-6 asked.
    CHECK(moments.covariance(0, 0) == Approx(e.var_x).epsilon(1e-6));
    CHECK(moments.covariance(1, 1) == Approx(e.var_v).epsilon(1e-6));
    CHECK(moments.covariance(0, 1) == Approx(e.cov_xv).epsilon(1e-6).margin(1e-12 * e.var_x));
    CHECK(moments.mean.norm() == 0.0);
  }
}

TEST_CASE("Transient closure: the Ornstein-Uhlenbeck rotor from a given rate", "[models]") {
  // J w' = T0 - c w + xi: mean T0 / c + (w0 - T0 / c) e^{-c t / J}, var pi S0 / (J c) (1 - e^{-2 c t / J}).
  auto rotor = make_plugin<drillsim::ElementModel>(
      "rigid_rotor", {{"inertia", 2.0}, {"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 0.0}});
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*rotor, friction.get(), system));
  mc::TransientPlan plan;
  plan.step = 1e-2;
  plan.record_steps = {100, 400, 2000};
  plan.start_mean = Eigen::VectorXd::Constant(1, 2.0);
  plan.start_covariance = Eigen::MatrixXd::Zero(1, 1);
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, 0.01, 0.0, {}, plan, out));
  for (const mc::TransientMoments& moments : out) {
    const double t = moments.time;
    INFO("t = " << t);
    CHECK(moments.mean(0) == Approx(0.5 + 1.5 * std::exp(-0.25 * t)).epsilon(1e-9));
    CHECK(moments.covariance(0, 0) == Approx(transient_pi * 0.01 / 1.0 * (1.0 - std::exp(-0.5 * t))).epsilon(1e-9));
  }
}

TEST_CASE("Transient closure: Duffing from rest reaches the stationary closure", "[models]") {
  auto duffing = make_plugin<drillsim::ElementModel>("nonlinear_oscillator",
                                                     {{"stiffness", 1.0}, {"damping", 0.5}, {"cubic_stiffness", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*duffing, nullptr, system));
  mc::ClosureResult stationary;
  REQUIRE(mc::gaussian_closure(system, 0.08, 0.0, {}, stationary));
  mc::TransientPlan plan;
  plan.step = 1e-2;
  plan.record_steps = {100, 8000};  // 1 s and 80 s = 20 decay times 2 m / c
  plan.start_mean = Eigen::VectorXd::Zero(2);
  plan.start_covariance = Eigen::MatrixXd::Zero(2, 2);
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, 0.08, 0.0, {}, plan, out));
  // At 1 s the cubic term has barely acted: below the linear oscillator's own transient, above 90 % of it.
  const ExactTransient linear = oscillator_from_rest(1.0, 0.5, 1.0, 0.08, 1.0);
  CHECK(out[0].covariance(0, 0) < linear.var_x);
  CHECK(out[0].covariance(0, 0) > 0.9 * linear.var_x);
  // The long-time limit: the fixed point (the remaining transient e^{-c t / m} = e^{-40} and slower modes of the
  // linearised system, all decaying at least as e^{-c t / (2 m)} = e^{-20}).
  CHECK(out[1].covariance(0, 0) == Approx(stationary.covariance(0, 0)).epsilon(1e-7));
  CHECK(out[1].covariance(1, 1) == Approx(stationary.covariance(1, 1)).epsilon(1e-7));
}
