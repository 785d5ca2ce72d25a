// Path integration with a nonlinear drift: the short-time Gaussian with the drift linearised along the mean path
// (the route a plugin law such as exponential friction takes) against the Duffing oscillator's exact stationary
// density (shared notes).
#include <catch2/catch.hpp>
#include <cmath>

#include "engines/path_integration/grid.hpp"
#include "pi/pi_test_support.hpp"

namespace engine = drillsim::path_integration;
using drillsim::test::pi::Duffing;
using drillsim::test::pi::LinearOscillator;

namespace {
double l1_on_nodes(const engine::Grid& grid, const std::vector<double>& p, const std::vector<double>& q) {
  std::vector<double> difference(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) difference[i] = std::abs(p[i] - q[i]);
  return grid.integral(difference);
}
}  // namespace

TEST_CASE("PI reaches the Duffing oscillator's stationary density (L1 < 0.02)", "[pi]") {
  // x'' + x' + x + x^3 = sqrt(2) xi: c / (pi S0) = 1, so p ~ exp(-(v^2/2 + x^2/2 + x^4/4)): var_v = 1, var_x = 0.469.
  const Duffing duffing(1.0, 1.0, 1.0, 2.0);
  // Cells of 0.3 x 0.625; tau = 0.25 gives sigma_x of one step 0.10, about 1.0 node spacing.
  const engine::Grid grid(engine::GridSpec{-3.0, 3.0, 20, -5.0, 5.0, 16, 4});
  std::vector<double> exact(grid.node_count()), start(grid.node_count());
  for (std::size_t a = 0; a < grid.x_nodes(); ++a)
    for (std::size_t b = 0; b < grid.v_nodes(); ++b) {
      const double x = grid.x()[a], v = grid.v()[b];
      exact[grid.index(a, b)] = duffing.stationary(x, v);
      start[grid.index(a, b)] = std::exp(-0.5 * (x * x / 0.5 + v * v));  // Gaussian, var_x 0.5
    }
  const double norm = grid.integral(exact);
  for (double& p : exact) p /= norm;
  engine::PathIntegrator pi(duffing, grid, std::nullopt);
  pi.start_density(start, 0.0);
  const double initial = l1_on_nodes(grid, pi.density(), exact);
  CHECK(initial > 0.05);  // the start is visibly not the answer
  engine::StepReport report;
  for (int step = 0; step < 20; ++step) {
    report = pi.step(0.25);
    REQUIRE_FALSE(report.linear);
    CHECK(report.step_error < 1e-12);
  }
  // After t = 5 the start's deviation has decayed (e^{-c t} = 7e-3 of it); what remains is the short-time
  // Gaussian and quadrature error. Measured L1 = 1.4e-3; the bound is 0.02.
  const double l1 = l1_on_nodes(grid, pi.density(), exact);
  INFO("Duffing: L1 " << initial << " -> " << l1 << " after 20 steps");
  CHECK(l1 < 0.02);
  CHECK(l1 < initial / 20.0);
  // The Duffing stationary var_x by quadrature of the exact density vs PI (var_v = pi S0 / c = 1 exactly).
  double exact_var_x = 0.0;
  {
    std::vector<double> weighted(exact.size());
    for (std::size_t a = 0; a < grid.x_nodes(); ++a)
      for (std::size_t b = 0; b < grid.v_nodes(); ++b)
        weighted[grid.index(a, b)] = exact[grid.index(a, b)] * grid.x()[a] * grid.x()[a];
    exact_var_x = grid.integral(weighted);
  }
  const engine::Gaussian m = pi.density_moments();
  CHECK(m.var_x == Approx(exact_var_x).epsilon(0.01));
  CHECK(m.var_v == Approx(1.0).epsilon(0.01));
  CHECK(report.outflow < 1e-3);
}

TEST_CASE("the nonlinear route on a linear system reproduces the exact linear kernel", "[pi]") {
  // A plugin law of unknown linearity works unchanged: declared nonlinear, a linear system goes through the
  // per-source RK4 mean and linearised covariance, which must agree with the shared exact kernel.
  const LinearOscillator oscillator(0.3, 1.0, 0.02, 0.1);
  const engine::Grid grid(engine::GridSpec{-0.6, 0.8, 20, -0.7, 0.7, 20, 4});
  engine::Options nonlinear;
  nonlinear.linearity = engine::Linearity::nonlinear;
  engine::PathIntegrator exact(oscillator, grid, std::nullopt), general(oscillator, grid, std::nullopt, nonlinear);
  exact.start_point(0.4, 0.1, 0.0);
  general.start_point(0.4, 0.1, 0.0);
  for (int step = 0; step < 6; ++step) {
    CHECK(exact.step(0.5).linear);
    CHECK_FALSE(general.step(0.5).linear);
  }
  const engine::Gaussian a = exact.density_moments(), b = general.density_moments();
  // RK4 on the Lyapunov equation: O(h^4) = 1e-5 relative per step with 8 sub-steps of 1/16.
  CHECK(b.mean_x == Approx(a.mean_x).margin(1e-8));
  CHECK(b.mean_v == Approx(a.mean_v).margin(1e-8));
  CHECK(b.var_x == Approx(a.var_x).epsilon(1e-4));
  CHECK(b.var_v == Approx(a.var_v).epsilon(1e-4));
  CHECK(b.cov_xv == Approx(a.cov_xv).margin(1e-4 * std::sqrt(a.var_x * a.var_v)));
  CHECK(l1_on_nodes(grid, exact.density(), general.density()) < 1e-3);
}
