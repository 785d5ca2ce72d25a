// [pi] The kernel-resolution rule (docs/path-integration.md 8.1) beyond the full steps of the 2-D engine: the 1-D
// first-order engine's kernel sd sqrt(G (1 - e^{-2 a tau}) / (2 a)) against the widest gap of its Gauss-Legendre
// nodes, the engine's own refusal on its actual kernels just below and above refuse_ratio, and the partial step
// a requested output instant between two step instants needs.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "engines/path_integration/first_order.hpp"
#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/kernel_resolution.hpp"

namespace {

namespace pi = drillsim::path_integration;

/// Ornstein-Uhlenbeck w' = -a w + sqrt(G) xi.
class OrnsteinUhlenbeck final : public pi::ScalarSystem {
 public:
  OrnsteinUhlenbeck(double a, double G) : a_(a), G_(G) {}
  void drift(const pi::ScalarDriftBlock& b) const override {
    for (std::size_t i = 0; i < b.count; ++i) {
      b.drift[i] = -a_ * b.w[i];
      if (b.slope != nullptr) b.slope[i] = -a_;
    }
  }
  [[nodiscard]] double noise_intensity() const override { return G_; }

 private:
  double a_, G_;
};

/// The widest gap between the nodes of `cells` equal cells on [low, high], written out from the Gauss points.
double widest_gap(double low, double high, std::size_t cells, std::size_t order) {
  std::vector<double> points, weights, nodes;
  pi::gauss_legendre(order, points, weights);
  const double width = (high - low) / static_cast<double>(cells);
  for (std::size_t c = 0; c < cells; ++c)
    for (double p : points) nodes.push_back(low + (static_cast<double>(c) + 0.5 + 0.5 * p) * width);
  double gap = 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i) gap = std::max(gap, nodes[i] - nodes[i - 1]);
  return gap;
}

}  // namespace

TEST_CASE("rate kernel resolution: the Ornstein-Uhlenbeck step variance and the node gap", "[pi]") {
  const double G = 0.06, a = 0.5, tau = 0.01, cell = 0.01;
  const pi::KernelResolution r = pi::rate_kernel_resolution(G, tau, a, 4, cell, 2.0);
  // The exact OU transition variance int_0^tau G e^{-2 a s} ds.
  CHECK(r.sigma_x * r.sigma_x == Approx(G * (1.0 - std::exp(-2.0 * a * tau)) / (2.0 * a)).epsilon(1e-12));
  CHECK(pi::rate_kernel_resolution(G, tau, 0.0, 4, cell, 2.0).sigma_x == Approx(std::sqrt(G * tau)).epsilon(1e-12));
  // 4 points: the widest gap is the middle one, 0.339981 of a cell (the boundary gap is 0.139 of a cell).
  CHECK(r.spacing == Approx(widest_gap(-1.0, 1.0, 200, 4)).epsilon(1e-12));
  CHECK(r.spacing == Approx(0.3399810435848563 * cell).epsilon(1e-12));
  // 2 points: the gap across the cell boundary, 1 - 1/sqrt(3) of a cell, is the widest.
  CHECK(pi::rate_kernel_resolution(G, tau, a, 2, cell, 2.0).spacing ==
        Approx(widest_gap(-1.0, 1.0, 200, 2)).epsilon(1e-12));
  CHECK(r.axis == "rate");
  CHECK(pi::describe(r, "tau", "rate_cells").find("sigma_rate") != std::string::npos);
}

TEST_CASE("rate kernel resolution: the proposed tau and cell count satisfy the rule", "[pi]") {
  const double G = 0.06, a = 0.5, cell = 0.04;
  const pi::KernelResolution bad = pi::rate_kernel_resolution(G, 1e-4, a, 4, cell, 4.0);
  REQUIRE(bad.ratio < pi::refuse_ratio);
  CHECK(pi::rate_kernel_resolution(G, bad.tau_needed * 1.001, a, 4, cell, 4.0).ratio >= pi::warn_ratio);
  CHECK(pi::rate_kernel_resolution(G, bad.tau_needed * 0.99, a, 4, cell, 4.0).ratio < pi::warn_ratio);
  const double fine = 4.0 / static_cast<double>(bad.cells_needed);
  CHECK(pi::rate_kernel_resolution(G, 1e-4, a, 4, fine, 4.0).ratio >= pi::warn_ratio);
  const double one_less = 4.0 / static_cast<double>(bad.cells_needed - 1);
  CHECK(pi::rate_kernel_resolution(G, 1e-4, a, 4, one_less, 4.0).ratio < pi::warn_ratio);
}

TEST_CASE("first-order engine: a step's kernel just below refuse_ratio is refused, just above it runs", "[pi]") {
  // OU with a = 0.5 s^-1, G = 0.06: stationary variance G / (2 a) = 0.06, on [-1.5, 1.5] in 100 cells. The tau
  // that puts the actual kernels' sd at ratio r of the widest gap h: G (1 - e^{-2 a tau}) / (2 a) = (r h)^2.
  const double a = 0.5, G = 0.06;
  const OrnsteinUhlenbeck system(a, G);
  pi::ScalarGridSpec grid;
  grid.low = -1.5, grid.high = 1.5, grid.cells = 100, grid.order = 4, grid.break_point = 0.0;
  const double h = widest_gap(grid.low, grid.high, grid.cells, grid.order);
  const auto tau_at = [&](double ratio) { return -std::log1p(-2.0 * a * ratio * h * ratio * h / G) / (2.0 * a); };
  // Within the engine's RK4 of the variance (8 sub-steps: exact to ~1e-12 here), so 1 % off either side is clear.
  CHECK_THROWS_AS(pi::stationary_first_order(system, grid, tau_at(0.99 * pi::refuse_ratio)), std::invalid_argument);
  const pi::ScalarStationary above = pi::stationary_first_order(system, grid, tau_at(1.01 * pi::refuse_ratio));
  CHECK(above.sigma_per_node == Approx(1.01 * pi::refuse_ratio).epsilon(1e-6));
  // The message names the rule and what to change.
  try {
    (void)pi::stationary_first_order(system, grid, tau_at(0.5 * pi::refuse_ratio));
    FAIL("not refused");
  } catch (const std::invalid_argument& error) {
    CHECK(std::string(error.what()).find("lengthen tau or use more cells") != std::string::npos);
  }
}

TEST_CASE("partial steps to output instants: their length after the step instant before them", "[pi]") {
  const double start = 1.25, tau = 0.1;
  CHECK(pi::partial_step(start + 0.3, start, tau) == 0.0);  // on the grid
  CHECK(pi::partial_step(start + 0.3 + 1e-12, start, tau) == 0.0);
  CHECK(pi::partial_step(start + 0.3 - 1e-12, start, tau) == 0.0);
  CHECK(pi::partial_step(start + 0.325, start, tau) == Approx(0.025).epsilon(1e-9));
  CHECK(pi::partial_step(start + 0.399, start, tau) == Approx(0.099).epsilon(1e-9));
  CHECK(pi::partial_step(start + 0.3 + 1e-6, start, tau) == Approx(1e-6).epsilon(1e-6));
  // The x-kernel of a partial step of tau / 8 is (1/8)^1.5 = 1/22.6 of the full step's (leading order).
  const double G = 2.0 * 3.141592653589793 * 0.08;
  pi::GridSpec spec;
  spec.x_min = -2.5, spec.x_max = 2.5, spec.x_cells = 40, spec.v_min = -4.2, spec.v_max = 4.2, spec.v_cells = 40;
  const pi::Grid g(spec);
  const double full = pi::x_kernel_resolution(G, 0.2, 0.0, 0.0, g.x(), 4, g.dx(), 5.0).ratio;
  const double part = pi::x_kernel_resolution(G, 0.025, 0.0, 0.0, g.x(), 4, g.dx(), 5.0).ratio;
  CHECK(part / full == Approx(std::pow(0.125, 1.5)).epsilon(1e-9));
}
