// The stick line of the path integration (seed Fig 4.5, eqs 4.21-4.23): probability conservation with stick
// mass, the drag-back onto the line against known answers, release from stick, and the two starting fields of
// Fig 4.4 on the chapter-4 base case.
#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "engines/path_integration/grid.hpp"
#include "pi/pi_test_support.hpp"

namespace engine = drillsim::path_integration;
using drillsim::test::pi::BaseCase;
using drillsim::test::pi::BaseCaseSlip;
using drillsim::test::pi::ConstantAcceleration;
using drillsim::test::pi::normal_cdf;

namespace {

double stuck_mean_x(const engine::PathIntegrator& pi) {
  double mass = 0.0, moment = 0.0;
  for (const engine::StuckMass& s : pi.stuck()) {
    mass += s.mass;
    moment += s.mass * s.x;
  }
  return moment / mass;
}

}  // namespace

TEST_CASE("PI conserves probability to 1e-6 per step with a stick line (base case, both starts)", "[pi]") {
  const BaseCaseSlip system;
  // The seed's x range with half its resolution (100 x 60 cells).
  const engine::Grid grid(engine::GridSpec{1.0, 3.5, 100, -0.8, 0.8, 60, 4});
  const double tau = BaseCase::slip_duration / 12.0;
  for (const double spread : {0.0, 0.051898}) {
    engine::PathIntegrator pi(system, grid, BaseCase::stick_line());
    pi.start_on_line(BaseCase::leave_x, spread, BaseCase::leave_time);
    double largest = 0.0;
    engine::StepReport report;
    for (int step = 1; step <= 14; ++step) {
      report = pi.step(tau);
      INFO("spread " << spread << " step " << step);
      CHECK(report.step_error < 1e-6);
      CHECK(std::abs(report.total - 1.0) < 1e-6 * step);
      largest = std::max(largest, report.step_error);
    }
    // By t13 + Delta almost all probability has entered stick (the deterministic cycle enters at t13).
    CHECK(report.stick_mass > 0.95);
    CHECK(report.outflow < 1e-9);
    INFO("largest step error " << largest);
    CHECK(largest < 1e-13);  // by construction the normalised kernel conserves to round-off
  }
}

TEST_CASE("one step onto the stick line moves exactly the Gaussian tail above it, at its x", "[pi]") {
  // x'' = sqrt(G) xi from (0, 0): after tau the state is Gaussian with var_v = G tau, cov = G tau^2 / 2,
  // var_x = G tau^3 / 3. With the line at v_s the stuck probability is Q(v_s / sigma_v) and its mean position
  // E[x | v > v_s] = rho sigma_x phi(h) / Q(h), h = v_s / sigma_v (the dragged mass keeps its x, Fig 4.5).
  const double G = 0.04, tau = 0.5, vs = 0.15;
  const ConstantAcceleration system(0.0, G);
  const engine::Grid grid(engine::GridSpec{-0.3, 0.3, 40, -0.8, 0.3, 44, 4});
  engine::StickLine line;
  line.velocity = vs;
  engine::Options options;
  options.truncation = 8.0;        // no truncation effect on the tail
  options.moment_matched = false;  // the plain Gaussian
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, 0.0, 0.0);
  const engine::StepReport report = pi.step(tau);
  const double sv = std::sqrt(G * tau), sx = std::sqrt(G * tau * tau * tau / 3.0);
  const double rho = (G * tau * tau / 2.0) / (sv * sx), h = vs / sv;
  const double tail = 1.0 - normal_cdf(h);
  const double phi = std::exp(-0.5 * h * h) / std::sqrt(2.0 * 3.14159265358979323846);
  // Quadrature: x nodes 0.004 apart against sigma_x = 0.041, v nodes 0.008 against sigma_v|x = 0.07.
  CHECK(report.stick_mass == Approx(tail).epsilon(1e-6));
  CHECK(report.density_mass == Approx(1.0 - tail).epsilon(1e-6));
  CHECK(stuck_mean_x(pi) == Approx(rho * sx * phi / tail).epsilon(1e-6));
  CHECK(std::abs(report.total - 1.0) < 1e-14);
  // No density is left at or above the line.
  for (std::size_t a = 0; a < grid.x_nodes(); ++a)
    for (std::size_t b = grid.first_v_node_at_or_above(vs); b < grid.v_nodes(); ++b)
      REQUIRE(pi.density()[grid.index(a, b)] == 0.0);
}

TEST_CASE("a drift carrying the mass across the line sticks it all, half a step apart (Fig 4.5)", "[pi]") {
  // x'' = 1 + sqrt(G) xi from (0, 0), stick line v = 1 that never releases, steps of 0.25. The mean reaches
  // the line at t = 1 (step 4): the upper half of the Gaussian sticks at x(1); the lower half crosses during
  // step 5 and is dragged back at its position at t = 1.25. Both then move with the line.
  const double G = 1e-3, tau = 0.25, vs = 1.0;
  const ConstantAcceleration system(1.0, G);
  const engine::Grid grid(engine::GridSpec{-0.1, 1.3, 175, -0.2, 1.0, 30, 4});
  engine::StickLine line;
  line.velocity = vs;
  engine::PathIntegrator pi(system, grid, line);
  pi.start_point(0.0, 0.0, 0.0);
  std::vector<double> stuck;
  for (int step = 1; step <= 6; ++step) {
    const engine::StepReport report = pi.step(tau);
    CHECK(report.step_error < 1e-13);
    stuck.push_back(report.stick_mass);
  }
  CHECK(stuck[2] < 1e-12);                       // t = 0.75: the mean is 8 sigma_v below the line
  CHECK(stuck[3] == Approx(0.5).margin(2e-3));   // t = 1: the mean is on the line
  CHECK(stuck[4] == Approx(1.0).margin(1e-10));  // t = 1.25: 8 sigma_v above
  CHECK(stuck[5] == Approx(1.0).margin(1e-10));
  // Expected mean position at t = 1.5 (sigma_v(1) = sqrt(G), cov_xv(1) = G / 2, phi(0) / (1/2) = 0.7979):
  //   upper half: x(1) + cov / sigma_v * 0.7979 = 0.5 + 0.012616, then + 0.5 v_s;
  //   lower half: x(1.25) - (cov + 0.25 G) / sigma_v * 0.7979 = 0.78125 - 0.018924, then + 0.25 v_s.
  const double sv = std::sqrt(G), factor = 2.0 * std::exp(0.0) / std::sqrt(2.0 * 3.14159265358979323846);
  const double upper = 0.5 + 0.5 * G / sv * factor + 0.5 * vs;
  const double lower = 0.78125 - (0.5 * G + 0.25 * G) / sv * factor + 0.25 * vs;
  const double expected = stuck[3] * upper + (1.0 - stuck[3]) * lower;
  CHECK(stuck_mean_x(pi) == Approx(expected).margin(2e-4));
}

TEST_CASE("stuck mass is released when it reaches the release position, part-way through a step", "[pi]") {
  // Stuck at x = 0.6 on the line v_s = 0.5, released at x = 1 (t = 0.8), then x'' = -1: at t = 1 it has
  // slipped 0.2: mean (1 + 0.5 * 0.2 - 0.02, 0.5 - 0.2) = (1.08, 0.3), covariance that of 0.2 of slip.
  const double G = 1e-2;
  const ConstantAcceleration system(-1.0, G);
  // The stuck mass runs along the line outside the grid; only the slip after the release needs nodes.
  const engine::Grid grid(engine::GridSpec{0.9, 1.3, 80, 0.0, 0.5, 20, 4});
  engine::StickLine line;
  line.velocity = 0.5;
  line.release_position = 1.0;
  engine::PathIntegrator pi(system, grid, line);
  pi.start_stuck({engine::StuckMass{0.6, 1.0}}, 0.0);
  for (int step = 1; step <= 3; ++step) {
    const engine::StepReport report = pi.step(0.25);
    CHECK(report.stick_mass == Approx(1.0).margin(1e-15));
    CHECK(pi.stuck().front().x == Approx(0.6 + 0.125 * step).margin(1e-14));
  }
  const engine::StepReport report = pi.step(0.25);
  CHECK(report.stick_mass < 1e-12);
  CHECK(std::abs(report.total - 1.0) < 1e-14);
  const engine::Gaussian m = pi.density_moments();
  CHECK(m.mean_x == Approx(1.08).margin(1e-6));
  CHECK(m.mean_v == Approx(0.3).margin(1e-6));
  // One kernel on the nodes: 4 sigma cut-edge quadrature, ~1e-4 of the variance.
  const double t = 0.2;
  CHECK(m.var_v == Approx(G * t).epsilon(5e-4));
  CHECK(m.cov_xv == Approx(G * t * t / 2.0).epsilon(5e-4));
  CHECK(m.var_x == Approx(G * t * t * t / 3.0).epsilon(5e-4));
}

TEST_CASE("base case: point start and Gaussian start follow the exact slip Gaussians until stick entry", "[pi]") {
  // Inside slip the base case is linear (Coulomb friction): from the leave point the state stays Gaussian with
  // mean = the deterministic slip path and covariance Phi S0 Phi^T + S(t), S0 = diag(s^2, 0) for the random-mu1
  // start (eq 4.23, Fig 4.4: s = W r_b std(mu1) / 2 pi K = 0.0519). The stick line only takes probability once
  // the distribution reaches it near t13, so points 2..10 are exact. On the seed's grid (200 x 120 cells), with
  // the friction reversing above the line as it does for the real law (the linear kernel must come from slip).
  const BaseCaseSlip system(true);
  const engine::Grid grid(engine::GridSpec{1.0, 3.5, 200, -0.8, 0.8, 120, 4});
  const double tau = BaseCase::slip_duration / 12.0;
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -1.0, -BaseCase::c;
  const BaseCaseSlip slip_law;  // the exact mean follows the slip law
  for (const double spread : {0.0, 0.051898}) {
    engine::PathIntegrator pi(system, grid, BaseCase::stick_line());
    pi.start_on_line(BaseCase::leave_x, spread, BaseCase::leave_time);
    for (int step = 1; step <= 9; ++step) {
      const engine::StepReport report = pi.step(tau);
      const double t = step * tau;
      const Eigen::Matrix2d phi = (A * t).exp();
      Eigen::Matrix2d S0 = Eigen::Matrix2d::Zero();
      S0(0, 0) = spread * spread;
      const Eigen::Matrix2d exact = phi * S0 * phi.transpose() + engine::van_loan_covariance(A, BaseCase::G(), t);
      double xm = BaseCase::leave_x, vm = BaseCase::stick_speed;
      engine::rk4_mean(slip_law, 1, &xm, &vm, BaseCase::leave_time, t, 400);
      const engine::Gaussian m = pi.total_moments();
      INFO("spread " << spread << " point " << step + 1);
      CHECK(report.stick_mass < 1e-9);
      CHECK(m.mean_x == Approx(xm).margin(2e-5));
      CHECK(m.mean_v == Approx(vm).margin(2e-5));
      // The seed's grid puts x nodes up to 1.2 sigma_x of one step apart: measured 0.4 % at point 2, falling
      // as the distribution widens.
      CHECK(m.var_x == Approx(exact(0, 0)).epsilon(0.01));
      CHECK(m.var_v == Approx(exact(1, 1)).epsilon(0.01));
      CHECK(m.cov_xv == Approx(exact(0, 1)).margin(0.01 * std::sqrt(exact(0, 0) * exact(1, 1))));
    }
  }
}

TEST_CASE("a Gaussian start tends to the point start as its spread shrinks", "[pi]") {
  // Half a period into slip the start's x spread has turned into v spread (Phi rotates the phase plane), so the
  // v marginal at point 7 tells the starts apart: sd_v 0.044 (spread 0.05), 0.028 (0.01), 0.027 (point).
  const BaseCaseSlip system;
  const engine::Grid grid(engine::GridSpec{1.5, 3.0, 120, -0.8, 0.6, 35, 4});
  const double tau = BaseCase::slip_duration / 12.0;
  auto marginal_after = [&](double spread) {
    engine::PathIntegrator pi(system, grid, BaseCase::stick_line());
    pi.start_on_line(BaseCase::leave_x, spread, BaseCase::leave_time);
    for (int step = 0; step < 6; ++step) pi.step(tau);
    return pi.v_marginal();
  };
  const std::vector<double> point = marginal_after(0.0);
  const double wide = engine::l1_distance(marginal_after(0.05), point, grid.dv());
  const double narrow = engine::l1_distance(marginal_after(0.01), point, grid.dv());
  CHECK(wide > 0.3);
  CHECK(narrow < wide / 5.0);
  REQUIRE_THROWS_WITH(engine::PathIntegrator(system, grid, BaseCase::stick_line()).start_on_line(2.6, 1e-4, 0.0),
                      Catch::Contains("below the x node spacing"));
  REQUIRE_THROWS_WITH(engine::PathIntegrator(system, grid, BaseCase::stick_line()).start_on_line(2.9, 0.05, 0.0),
                      Catch::Contains("leaves the grid"));
}

TEST_CASE("L1 distance of marginals", "[pi]") {
  CHECK(engine::l1_distance({1.0, 0.0}, {0.0, 1.0}, 0.5) == Approx(1.0));
  CHECK(engine::l1_distance({0.5, 0.5}, {0.5, 0.5}, 1.0) == 0.0);
  REQUIRE_THROWS_WITH(engine::l1_distance({1.0}, {1.0, 2.0}, 1.0), Catch::Contains("same cells"));
  REQUIRE_THROWS_WITH(engine::l1_distance({1.0}, {1.0}, 0.0), Catch::Contains("width must be > 0"));
}
