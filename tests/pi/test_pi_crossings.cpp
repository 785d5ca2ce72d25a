// [pi] Stick-line crossings inside a step (Options::bridge_crossings, docs/path-integration.md section 2.1):
// the Brownian-bridge share exp(-2 d0 d1 / (G tau)) of each transition, integrated over the end values, must give
// the exact first-passage probability of the speed to the line; probability is conserved; and the grid bound
// the probability leaves through is reported (issue 13 item 7).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "pi/pi_test_support.hpp"

namespace {

using namespace drillsim::test::pi;

/// P(max over [0, tau] of mu t + sqrt(G) B_t >= d), d > 0: the first passage of a Brownian motion with drift
/// (reflection principle with the Girsanov factor e^{2 mu d / G}).
double first_passage(double mu, double G, double tau, double d) {
  const double s = std::sqrt(G * tau);
  return normal_cdf((mu * tau - d) / s) + std::exp(2.0 * mu * d / G) * normal_cdf((-mu * tau - d) / s);
}

/// One step of x'' = mu + sqrt(G) xi from (0, 0) with the stick line at v = d.
engine::StepReport one_step_to_line(double mu, double d, bool bridge) {
  const double G = 0.04, tau = 0.5;
  const ConstantAcceleration system(mu, G);
  const engine::Grid grid(engine::GridSpec{-0.3, 0.3, 40, -0.8, 0.3, 44, 4});
  engine::StickLine line;
  line.velocity = d;
  engine::Options options;
  options.truncation = 8.0;        // no truncation effect on the tail
  options.moment_matched = false;  // the plain Gaussian
  options.bridge_crossings = bridge;
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, 0.0, 0.0);
  return pi.step(tau);
}

}  // namespace

TEST_CASE("bridge crossings: one PI step against the first passage of a Brownian motion with drift", "[pi]") {
  const double G = 0.04, tau = 0.5;  // sigma_v = 0.141 over the step, v nodes 0.0063 apart
  for (const double mu : {0.0, 0.2, -0.2}) {
    for (const double d : {0.05, 0.15}) {
      CAPTURE(mu, d);
      const engine::StepReport with = one_step_to_line(mu, d, true);
      const engine::StepReport without = one_step_to_line(mu, d, false);
      // Without the bridge the line holds the end-of-step tail P(v1 >= d) only (test above); with it, every path
      // that touched the line. The two differ by 0.05-0.27 here, so a wrong or missing bridge cannot pass.
      const double tail = 1.0 - normal_cdf((d - mu * tau) / std::sqrt(G * tau));
      CHECK(without.stick_mass == Approx(tail).epsilon(1e-6));
      // The Gauss-Legendre quadrature of the smooth product q(v1) exp(-2 d (d - v1) / (G tau)): measured
      // 1e-8 relative at this resolution; 1e-5 leaves room and still sees a 1e-3 error of the form.
      CHECK(with.stick_mass == Approx(first_passage(mu, G, tau, d)).epsilon(1e-5));
      CHECK(with.stick_mass - without.stick_mass > 0.04);
      CHECK(std::abs(with.total - 1.0) < 1e-14);  // moved, not created
    }
  }
}

TEST_CASE("bridge crossings: a source above the entry velocity is not corrected (it has not armed)", "[pi]") {
  // A point on the line itself (d0 = 0) starts in the band: the bridge factor would be 1 everywhere, which is
  // the Monte Carlo solver's un-armed sample re-sticking at once. The engine must leave it alone.
  const double G = 0.04;
  const ConstantAcceleration system(-0.3, G);
  const engine::Grid grid(engine::GridSpec{-0.3, 0.3, 40, -0.8, 0.3, 44, 4});
  engine::StickLine line;
  line.velocity = 0.0;
  line.release_position = -1.0;  // released at once: slips on from the line
  engine::Options plain, bridged;
  bridged.bridge_crossings = true;
  engine::PathIntegrator a(system, grid, line, plain), b(system, grid, line, bridged);
  a.start_point(0.0, 0.0, 0.0);
  b.start_point(0.0, 0.0, 0.0);
  const engine::StepReport ra = a.step(0.5), rb = b.step(0.5);
  CHECK(rb.line_mass == ra.line_mass);
  CHECK(rb.density_mass == ra.density_mass);
}

TEST_CASE("PI reports the probability leaving through each grid bound", "[pi]") {
  // x'' = mu + sqrt(G) xi from (0, 0), no stick line: after tau the v marginal is N(mu tau, G tau), so the mass
  // below v_min and above v_max is known exactly (the x range is wide enough to keep everything).
  const double G = 0.04, tau = 0.5, mu = -0.6;
  const ConstantAcceleration system(mu, G);
  const engine::Grid grid(engine::GridSpec{-0.5, 0.5, 50, -0.4, 0.3, 28, 4});
  engine::Options options;
  options.truncation = 8.0;
  options.moment_matched = false;
  engine::PathIntegrator pi(system, grid, std::nullopt, options);
  pi.start_point(0.0, 0.0, 0.0);
  const engine::StepReport report = pi.step(tau);
  const double s = std::sqrt(G * tau);
  const double below = normal_cdf((-0.4 - mu * tau) / s), above = 1.0 - normal_cdf((0.3 - mu * tau) / s);
  CHECK(below > 0.2);  // a real outflow
  CHECK(report.outflow_by_bound[2] == Approx(below).epsilon(1e-6));
  CHECK(report.outflow_by_bound[3] == Approx(above).epsilon(1e-4));
  CHECK(report.outflow_by_bound[0] < 1e-12);
  CHECK(report.outflow_by_bound[1] < 1e-12);
  CHECK(report.outflow == Approx(below + above).epsilon(1e-6));
  CHECK(pi.outflow(engine::Bound::v_min) == report.outflow_by_bound[2]);
  CHECK(report.unresolved == 0.0);
}

TEST_CASE("PI: a kernel narrower than the node spacing is reported as unresolved, not as outflow", "[pi]") {
  // sigma_x of a step of 0.01 is sqrt(G tau^3 / 3) = 1.2e-4, against x nodes 0.04-0.06 apart: no node lies inside
  // the ellipse of a source between nodes, and the mass is lost inside the grid.
  const double G = 0.04;
  const ConstantAcceleration system(0.0, G);
  const engine::Grid grid(engine::GridSpec{-0.5, 0.5, 10, -0.4, 0.4, 28, 2});
  engine::PathIntegrator pi(system, grid, std::nullopt, engine::Options{});
  pi.start_point(0.013, 0.0, 0.0);
  const engine::StepReport report = pi.step(0.01);
  CHECK(report.unresolved == Approx(1.0).epsilon(1e-12));
  for (double side : report.outflow_by_bound) CHECK(side == 0.0);
}

namespace {

/// One PI step of RampAcceleration from (0, -d0) with the stick line at v = 0.
engine::StepReport one_ramp_step(double a0, double a1, double G, double tau, double d0, bool curvature) {
  const RampAcceleration system(a0, a1, G);
  const engine::Grid grid(engine::GridSpec{-0.2, 0.2, 40, -0.6, 0.0, 60, 4});
  engine::StickLine line;
  line.velocity = 0.0;
  engine::Options options;
  options.truncation = 8.0;
  options.moment_matched = false;
  options.bridge_crossings = true;
  options.bridge_curvature = curvature;
  engine::PathIntegrator pi(system, grid, line, options);
  pi.start_point(0.0, -d0, 0.0);
  return pi.step(tau);
}

}  // namespace

TEST_CASE(
    "bridge crossings with a drift that changes along the step: the curved bridge against a fine 1-D "
    "reference",
    "[pi]") {
  // Chapter-4-like numbers at the end of slip: G = 2 pi S0 = 1.26e-3, one marked interval tau = 0.316, the speed
  // rising to the line at 0.3-0.6 with an acceleration falling by 0.6-1.5 per unit time (the mean path bulges
  // 0.0075-0.019 towards the line, 0.4-0.9 of sqrt(G tau)).
  const double G = 2.0 * std::numbers::pi * 2e-4, tau = 0.316;
  struct Case {
    double d0, a0, a1;
  };
  for (const Case c : {Case{0.05, 0.3, -0.6}, Case{0.1, 0.5, -0.6}, Case{0.15, 0.6, -1.5}}) {
    CAPTURE(c.d0, c.a0, c.a1);
    const double reference = ramp_first_passage(c.a0, c.a1, G, tau, c.d0, 64, 1200);
    // The reference is converged in its substeps: 32 -> 64 moves it by less than a tenth of the plain error.
    const double coarser = ramp_first_passage(c.a0, c.a1, G, tau, c.d0, 32, 1200);
    const double curved = one_ramp_step(c.a0, c.a1, G, tau, c.d0, true).stick_mass;
    const double plain = one_ramp_step(c.a0, c.a1, G, tau, c.d0, false).stick_mass;
    CAPTURE(reference, coarser, curved, plain);
    CHECK(std::abs(reference - coarser) < 0.1 * (reference - plain));
    // The frozen-drift bridge misses the bulge: low by 0.0030-0.025 here. The curved bridge (two half-step
    // bridges joined at the bulged midpoint) removes at least a third of that and never overshoots; with the
    // bulge's sign reversed it would fall further below the plain value.
    CHECK(reference - plain > 0.002);
    CHECK(curved > plain);
    CHECK(reference - curved < (2.0 / 3.0) * (reference - plain));
    CHECK(curved < reference + 1e-4);
  }
}
