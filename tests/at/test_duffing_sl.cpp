// Statistical linearisation + stochastic Newmark on a Duffing oscillator, m x'' + c x' + k x + eps x^3 = w(t),
// against the known Gaussian (SL) result (issue 6):
//   sigma^2 = (-1 + sqrt(1 + 12 eps sigma0^2 / k)) / (6 eps / k),   sigma0^2 = pi S0 / (c k),
// the fixed point of k_e = k + 3 eps sigma^2 (eq 5.21 for f = eps x^3) with sigma^2 = pi S0 / (c k_e).
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>

#include "engines/axial_torsional/stochastic_newmark.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::at;

constexpr double pi = 3.141592653589793238462643383279502884;

struct Stationary {
  double variance = 0.0, velocity_variance = 0.0, mean = 0.0;
};

Stationary run_duffing(double m, double c, double k, double eps, double S0, double dt, double duration) {
  NewmarkStep step(Eigen::MatrixXd::Constant(1, 1, m), Eigen::MatrixXd::Constant(1, 1, c),
                   Eigen::MatrixXd::Constant(1, 1, k), 0, dt);
  StochasticNewmark scheme(step, {0, S0});
  GaussianState state;
  state.mean = Eigen::VectorXd::Zero(2);
  state.covariance = RowMatrix::Zero(2, 2);
  // Eqs 5.19-5.21 for f(x) = eps x^3 with x ~ N(mu, s^2): k_e = 3 eps (mu^2 + s^2), f0 = E[f] - k_e mu = -2 eps mu^3.
  auto linearise = [&](const GaussianState& s, std::size_t, EquivalentLinearSystem& out) -> Status {
    const double mu = s.mean(0), var = s.covariance(0, 0);
    out.stiffness.column = 0;
    out.stiffness.entries = {{0, 3.0 * eps * (mu * mu + var)}};
    out.load = Eigen::VectorXd::Constant(1, 2.0 * eps * mu * mu * mu);
    return Status::ok();
  };
  auto observe = [](std::size_t, const GaussianState&) { return Status::ok(); };
  const Status status = scheme.run(state, static_cast<std::size_t>(std::llround(duration / dt)), linearise, observe);
  REQUIRE(status.is_ok());
  return {state.covariance(0, 0), state.covariance(1, 1), state.mean(0)};
}

TEST_CASE("SL + stochastic Newmark on a Duffing oscillator reaches the Gaussian fixed point", "[at]") {
  const double m = 1.0, c = 0.2, k = 1.0;  // omega_n = 1 rad/s, zeta = 0.1
  const double S0 = 0.2 / pi;              // sigma0^2 = pi S0 / (c k) = 1
  const double sigma0_sq = pi * S0 / (c * k);
  for (double eps : {0.0, 0.05, 0.25, 1.0}) {
    CAPTURE(eps);
    // 100 s is 20 decay times 1 / (2 zeta omega) of the variance; omega dt = 0.01.
    const Stationary s = run_duffing(m, c, k, eps, S0, 0.01, 100.0);
    const double expected =
        eps == 0.0 ? sigma0_sq : (-1.0 + std::sqrt(1.0 + 12.0 * eps * sigma0_sq / k)) / (6.0 * eps / k);
    // The trapezoidal rule's stationary variance differs from the continuous one by O((omega dt)^2) = 1e-4.
    CHECK(s.variance == Approx(expected).epsilon(2e-4));
    CHECK(s.velocity_variance == Approx(pi * S0 / (c * m)).epsilon(2e-4));  // independent of k_e
    CHECK(std::abs(s.mean) < 1e-14);
  }
  // At eps = 0.25 the fixed point is sigma^2 = 2/3; the Duffing oscillator's exact (non-Gaussian) stationary
  // variance from p ~ exp(-(c / pi S0)(k x^2/2 + eps x^4/4)) is 0.69026: SL underestimates it by 3.4 %.
  double z = 0.0, second = 0.0;
  for (int i = -4000; i <= 4000; ++i) {
    const double x = i * 2.5e-3, p = std::exp(-(c / (pi * S0)) * (k * x * x / 2 + 0.25 * x * x * x * x / 4));
    z += p, second += x * x * p;
  }
  CHECK(second / z == Approx(0.69026).epsilon(1e-4));
  CHECK(run_duffing(m, c, k, 0.25, S0, 0.01, 100.0).variance / (second / z) == Approx(0.96582).epsilon(3e-4));
}

TEST_CASE("stochastic Newmark of a linear oscillator: the exact stationary variances as dt -> 0", "[at]") {
  // x'' + 2 zeta w x' + w^2 x = w(t): var(x) = pi S0 / (2 zeta w^3), var(x') = pi S0 / (2 zeta w) (shared notes).
  const double w = 3.0, zeta = 0.05, S0 = 0.01;
  const Stationary coarse = run_duffing(1.0, 2 * zeta * w, w * w, 0.0, S0, 0.02, 150.0);
  const Stationary fine = run_duffing(1.0, 2 * zeta * w, w * w, 0.0, S0, 0.005, 150.0);
  const double exact = pi * S0 / (2 * zeta * w * w * w);
  CHECK(fine.variance == Approx(exact).epsilon(2e-4));
  CHECK(fine.velocity_variance == Approx(pi * S0 / (2 * zeta * w)).epsilon(2e-4));
  // Second order in dt: the error shrinks about 16 times for a 4 times smaller step.
  const double ratio = (coarse.variance - exact) / (fine.variance - exact);
  CHECK(ratio == Approx(16.0).epsilon(0.15));
}

}  // namespace
