// Path integration of linear systems against exact results: the transient covariance of seed eqs 4.30-4.32
// (and Van Loan's method, an independent derivation), the stationary variance pi S0 / (2 zeta w^3), and the
// exact propagation of a Gaussian start.
#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/transition.hpp"
#include "pi/pi_test_support.hpp"

namespace engine = drillsim::path_integration;
using drillsim::test::pi::LinearOscillator;

TEST_CASE("Gauss-Legendre rules integrate polynomials of degree 2n-1 exactly", "[pi]") {
  for (std::size_t n = 1; n <= 8; ++n) {
    std::vector<double> x, w;
    engine::gauss_legendre(n, x, w);
    for (std::size_t degree = 0; degree < 2 * n; ++degree) {
      double sum = 0.0;
      for (std::size_t k = 0; k < n; ++k) sum += w[k] * std::pow(x[k], static_cast<double>(degree));
      const double exact = degree % 2 == 1 ? 0.0 : 2.0 / static_cast<double>(degree + 1);
      REQUIRE(sum == Approx(exact).margin(1e-14));
    }
  }
}

TEST_CASE("Van Loan covariance equals seed eqs 4.30-4.32 and tends to the stationary variance", "[pi]") {
  // Two independent derivations of the same integral: they agree to round-off only if both are right.
  for (const double xi : {0.05, 0.1725, 0.5, 0.9}) {
    const double G = 2.0 * 3.14159265358979323846 * 2e-4;
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -1.0, -2.0 * xi;
    for (const double t : {0.01, 0.3, 1.0, 3.7, 12.0}) {
      const Eigen::Matrix2d S = engine::van_loan_covariance(A, G, t);
      const engine::Gaussian seed = engine::oscillator_covariance(G, xi, 1.0, t);
      const double scale = G / (4.0 * xi);
      CHECK(S(0, 0) == Approx(seed.var_x).margin(1e-13 * scale));
      CHECK(S(1, 1) == Approx(seed.var_v).margin(1e-13 * scale));
      CHECK(S(0, 1) == Approx(seed.cov_xv).margin(1e-13 * scale));
    }
    const engine::Gaussian stationary = engine::oscillator_stationary(G, xi, 1.0);
    const Eigen::Matrix2d late = engine::van_loan_covariance(A, G, 400.0 / xi);
    CHECK(late(0, 0) == Approx(stationary.var_x).epsilon(1e-12));
    CHECK(late(1, 1) == Approx(stationary.var_v).epsilon(1e-12));
    CHECK(std::abs(late(0, 1)) < 1e-12 * stationary.var_x);
  }
  // Short-time limit: var_x ~ G t^3 / 3, cov ~ G t^2 / 2, var_v ~ G t.
  const engine::Gaussian short_time = engine::oscillator_covariance(1.0, 0.2, 1.0, 1e-3);
  CHECK(short_time.var_x == Approx(1e-9 / 3.0).epsilon(1e-3));
  CHECK(short_time.cov_xv == Approx(1e-6 / 2.0).epsilon(1e-3));
  CHECK(short_time.var_v == Approx(1e-3).epsilon(1e-3));
}

TEST_CASE("linearised short-time covariance of a linear system matches Van Loan", "[pi]") {
  const LinearOscillator oscillator(0.1725, 1.0, 0.5);
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -1.0, -0.345;
  const Eigen::Matrix2d exact = engine::van_loan_covariance(A, 0.5, 0.3);
  const double x = 2.0, v = 0.1;
  engine::Gaussian g;
  engine::linearised_step(oscillator, 1, &x, &v, 0.0, 0.3, 8, &g);
  // RK4 with 8 sub-steps of h = 0.0375: global error O(h^4) = 2e-6 relative (measured 1.5e-6).
  CHECK(g.var_x == Approx(exact(0, 0)).epsilon(1e-5));
  CHECK(g.cov_xv == Approx(exact(0, 1)).epsilon(1e-5));
  CHECK(g.var_v == Approx(exact(1, 1)).epsilon(1e-5));
  double xm, vm;
  oscillator.mean(x, v, 0.3, xm, vm);
  CHECK(g.mean_x == Approx(xm).margin(1e-10));
  CHECK(g.mean_v == Approx(vm).margin(1e-10));
}

TEST_CASE("linearity is detected from the drift and a false declaration is refused", "[pi]") {
  const LinearOscillator oscillator(0.2, 1.3, 0.1, 0.7);
  const engine::LinearFit fit = engine::detect_linearity(oscillator, -1.0, 3.0, -2.0, 0.5, 0.0, 1.0);
  CHECK(fit.linear);
  CHECK(fit.k_x == Approx(-1.69).epsilon(1e-12));
  CHECK(fit.k_v == Approx(-0.52).epsilon(1e-12));
  const drillsim::test::pi::Duffing duffing(0.5, 1.0, 1.0, 1.0);
  CHECK_FALSE(engine::detect_linearity(duffing, -1.0, 1.0, -1.0, 1.0, 0.0, 1.0).linear);

  const engine::Grid grid(engine::GridSpec{-2.0, 2.0, 8, -2.0, 2.0, 8, 4});
  engine::Options options;
  options.linearity = engine::Linearity::linear;
  engine::PathIntegrator pi(duffing, grid, std::nullopt, options);
  pi.start_point(0.0, 0.0, 0.0);
  REQUIRE_THROWS_WITH(pi.step(0.5), Catch::Contains("declared linear"));
}

namespace {

struct OscillatorRun {
  double worst_covariance = 0.0;  // largest |PI - exact| of var_x, var_v, cov over all steps, / stationary var
  double worst_mean = 0.0;
  drillsim::path_integration::Gaussian last;
  double outflow = 0.0;
};

// xi = 0.5, w = 1, G = 0.02: stationary var_x = var_v = G / (4 xi) = 0.01 (pi S0 / (2 zeta w^3), G = 2 pi S0);
// point start (0.3, 0), `steps` steps of 0.5, grid +-6 stationary sigma with `cells` cells per axis.
OscillatorRun run_oscillator(std::size_t cells, double truncation, int steps) {
  const double xi = 0.5, G = 0.02, tau = 0.5, x0 = 0.3, v0 = 0.0;
  const LinearOscillator oscillator(xi, 1.0, G);
  const engine::Grid grid(engine::GridSpec{-0.6, 0.6, cells, -0.6, 0.6, cells, 4});
  engine::Options options;
  options.truncation = truncation;
  engine::PathIntegrator pi(oscillator, grid, std::nullopt, options);
  pi.start_point(x0, v0, 0.0);
  const double scale = engine::oscillator_stationary(G, xi, 1.0).var_x;
  OscillatorRun run;
  for (int step = 1; step <= steps; ++step) {
    const engine::StepReport report = pi.step(tau);
    REQUIRE(report.linear);
    REQUIRE(report.step_error < 1e-12);
    const double t = step * tau;
    const engine::Gaussian m = pi.density_moments();
    const engine::Gaussian exact = engine::oscillator_covariance(G, xi, 1.0, t);
    double xm, vm;
    oscillator.mean(x0, v0, t, xm, vm);
    run.worst_mean = std::max({run.worst_mean, std::abs(m.mean_x - xm), std::abs(m.mean_v - vm)});
    run.worst_covariance =
        std::max({run.worst_covariance, std::abs(m.var_x - exact.var_x) / scale,
                  std::abs(m.var_v - exact.var_v) / scale, std::abs(m.cov_xv - exact.cov_xv) / scale});
    run.last = m;
    run.outflow = report.outflow;
  }
  return run;
}

}  // namespace

TEST_CASE("PI of a linear oscillator from a point start follows the exact transient and stationary covariance",
          "[pi]") {
  // The seed's method (4 sigma truncation) on a grid whose node spacing is 0.58 sigma_x of one step.
  // Its covariance error has two parts: the Gauss quadrature of the kernel, which falls fast with resolution
  // (see the next test), and the quadrature of the kernel's cut edge at 4 sigma, where the density jumps by
  // e^{-8} = 3.4e-4 of its peak: that part does not converge with the grid and bounds the error at ~1e-4 of
  // the variance. Tolerance 2e-4 of the stationary variance (measured 6.7e-5); a real error (a wrong G, a
  // lost step, the -0.27 % of an unmatched truncation) is 10 to 100 times larger.
  const OscillatorRun run = run_oscillator(30, 4.0, 8);
  INFO("worst covariance error " << run.worst_covariance << " of the stationary variance");
  CHECK(run.worst_covariance < 2e-4);
  CHECK(run.worst_mean < 2e-5);
  CHECK(run.outflow < 1e-7);  // +-6 stationary sigma: ~1e-9 per step leaves the grid
}

TEST_CASE("PI keeps the linear oscillator's stationary density: var = pi S0 / (2 zeta w^3)", "[pi]") {
  // Start from the exact stationary Gaussian (var_x = var_v = G / (4 xi) = 0.01, cov = 0) on the grid and check
  // that PI holds it. Tolerance 2e-4 relative as above (the 4 sigma cut edge); the stationary state of a
  // wrong scheme drifts by far more within a few steps (a 1 % error in G moves var by 1 % of its deficit per
  // unit e^{-2 xi t}, i.e. 0.6 % after the four steps here).
  const double xi = 0.5, G = 0.02, tau = 0.5;
  const LinearOscillator oscillator(xi, 1.0, G);
  const engine::Grid grid(engine::GridSpec{-0.6, 0.6, 24, -0.6, 0.6, 24, 4});
  const engine::Gaussian exact = engine::oscillator_stationary(G, xi, 1.0);
  std::vector<double> start(grid.node_count());
  for (std::size_t a = 0; a < grid.x_nodes(); ++a)
    for (std::size_t b = 0; b < grid.v_nodes(); ++b)
      start[grid.index(a, b)] =
          std::exp(-0.5 * (grid.x()[a] * grid.x()[a] / exact.var_x + grid.v()[b] * grid.v()[b] / exact.var_v));
  engine::PathIntegrator pi(oscillator, grid, std::nullopt);
  pi.start_density(start, 0.0);
  for (int step = 1; step <= 4; ++step) {
    const engine::StepReport report = pi.step(tau);
    CHECK(report.step_error < 1e-12);
    // The grid holds +-6 sigma: the mass beyond it (2e-9 per axis and step) leaves as outflow.
    CHECK(report.outflow < 1e-8 * step);
    const engine::Gaussian m = pi.density_moments();
    INFO("step " << step);
    CHECK(m.var_x == Approx(exact.var_x).epsilon(2e-4));
    CHECK(m.var_v == Approx(exact.var_v).epsilon(2e-4));
    CHECK(std::abs(m.cov_xv) < 2e-4 * exact.var_x);
    CHECK(std::abs(m.mean_x) < 1e-6);
    CHECK(std::abs(m.mean_v) < 1e-6);
  }
}

TEST_CASE("the PI covariance error is a quadrature error that vanishes as the grid resolves the kernel", "[pi]") {
  // With a 6 sigma truncation the cut edge is negligible (e^{-18}), leaving the quadrature error alone:
  // measured 2.4e-4 at 20 cells (node spacing 0.86 sigma_x) and 2.3e-6 at 30 cells (0.58 sigma_x).
  const OscillatorRun coarse = run_oscillator(20, 6.0, 5);
  const OscillatorRun fine = run_oscillator(30, 6.0, 5);
  CHECK(fine.worst_covariance < 1e-5);
  CHECK(fine.worst_covariance < coarse.worst_covariance / 20.0);
  CHECK(fine.worst_mean < 2e-6);
}

TEST_CASE("without moment matching the truncation bias is the predicted -0.27 % of the covariance", "[pi]") {
  const double xi = 0.5, G = 0.02, tau = 0.5;
  const LinearOscillator oscillator(xi, 1.0, G);
  const engine::Grid grid(engine::GridSpec{-0.6, 0.6, 20, -0.6, 0.6, 20, 4});
  engine::Options options;
  options.moment_matched = false;
  engine::PathIntegrator pi(oscillator, grid, std::nullopt, options);
  pi.start_point(0.0, 0.0, 0.0);
  for (int step = 0; step < 4; ++step) pi.step(tau);
  const engine::Gaussian exact = engine::oscillator_covariance(G, xi, 1.0, 4 * tau);
  const double bias = 1.0 - engine::truncated_variance_factor(4.0);
  CHECK(bias == Approx(0.002683).epsilon(1e-3));
  CHECK(pi.density_moments().var_v / exact.var_v - 1.0 == Approx(-bias).margin(5e-5));
}

TEST_CASE("PI propagates a Gaussian start exactly: Phi S0 Phi^T + S(t)", "[pi]") {
  const double xi = 0.3, G = 0.01, tau = 0.4;
  const LinearOscillator oscillator(xi, 1.0, G, 0.2);  // static offset 0.2
  const engine::Grid grid(engine::GridSpec{-0.4, 0.8, 24, -0.6, 0.6, 24, 4});
  // Start: N((0.3, -0.1), diag(0.05^2, 0.08^2)) at the nodes.
  const double mx = 0.3, mv = -0.1, sx = 0.05, sv = 0.08;
  std::vector<double> start(grid.node_count());
  for (std::size_t a = 0; a < grid.x_nodes(); ++a)
    for (std::size_t b = 0; b < grid.v_nodes(); ++b) {
      const double zx = (grid.x()[a] - mx) / sx, zv = (grid.v()[b] - mv) / sv;
      start[grid.index(a, b)] = std::exp(-0.5 * (zx * zx + zv * zv));
    }
  engine::PathIntegrator pi(oscillator, grid, std::nullopt);
  pi.start_density(start, 0.0);
  Eigen::Matrix2d A, S0;
  A << 0.0, 1.0, -1.0, -2.0 * xi;
  S0 << sx * sx, 0.0, 0.0, sv * sv;
  for (int step = 1; step <= 10; ++step) {
    pi.step(tau);
    const double t = step * tau;
    const Eigen::Matrix2d phi = (A * t).exp();
    const Eigen::Matrix2d exact = phi * S0 * phi.transpose() + engine::van_loan_covariance(A, G, t);
    double xm, vm;
    oscillator.mean(mx, mv, t, xm, vm);
    const engine::Gaussian m = pi.density_moments();
    INFO("step " << step);
    CHECK(m.mean_x == Approx(xm).margin(1e-6));
    CHECK(m.mean_v == Approx(vm).margin(1e-6));
    // The start's own quadrature error (a Gaussian of 0.05 on nodes 0.017 apart) is ~1e-7 of its variance.
    CHECK(m.var_x == Approx(exact(0, 0)).epsilon(1e-4));
    CHECK(m.var_v == Approx(exact(1, 1)).epsilon(1e-4));
    CHECK(m.cov_xv == Approx(exact(0, 1)).margin(1e-4 * std::sqrt(exact(0, 0) * exact(1, 1))));
  }
}
