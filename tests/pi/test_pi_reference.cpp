// The windowed path integration against the straightforward implementation of the same method (every source
// against every node, the transition recomputed per source), and its independence of the thread count.
#include <catch2/catch.hpp>
#include <cmath>

#include "engines/path_integration/grid.hpp"
#include "pi/pi_test_support.hpp"

namespace engine = drillsim::path_integration;
using drillsim::test::pi::Duffing;
using drillsim::test::pi::LinearOscillator;
using drillsim::test::pi::thread_for;

namespace {

engine::StickLine test_line() {
  engine::StickLine line;
  line.velocity = 0.3;
  line.entry_velocity = 0.29;
  line.release_position = 0.2;
  return line;
}

/// Runs both kernels side by side and compares every node density (relative to the largest), the line, stick
/// and outflow probabilities after each step.
void compare(const engine::System& system, const engine::Grid& grid, double x0, double v0, int steps, double tau,
             double least_stick) {
  engine::Options windowed, all_pairs;
  all_pairs.kernel = engine::Options::Kernel::all_pairs;
  engine::PathIntegrator fast(system, grid, test_line(), windowed), slow(system, grid, test_line(), all_pairs);
  fast.start_point(x0, v0, 0.0);
  slow.start_point(x0, v0, 0.0);
  for (int step = 1; step <= steps; ++step) {
    const engine::StepReport a = fast.step(tau), b = slow.step(tau);
    double peak = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < grid.node_count(); ++i) {
      peak = std::max(peak, std::abs(slow.density()[i]));
      worst = std::max(worst, std::abs(fast.density()[i] - slow.density()[i]));
    }
    INFO("step " << step);
    CHECK(a.sources == b.sources);
    CHECK(worst <= 1e-12 * peak);
    CHECK(a.line_mass == Approx(b.line_mass).margin(1e-14));
    CHECK(a.stick_mass == Approx(b.stick_mass).margin(1e-14));
    CHECK(a.outflow == Approx(b.outflow).margin(1e-14));
    CHECK(std::abs(a.total - 1.0) < 1e-13);
  }
  CHECK(fast.balance().stick_mass > least_stick);  // the line was exercised
}

}  // namespace

TEST_CASE("windowed PI equals the all-pairs implementation (linear system with a stick line)", "[pi]") {
  const LinearOscillator oscillator(0.2, 1.0, 0.05);
  const engine::Grid grid(engine::GridSpec{-0.6, 0.6, 14, -0.6, 0.6, 14, 4});
  compare(oscillator, grid, 0.25, 0.3, 8, 0.4, 0.01);
}

TEST_CASE("windowed PI equals the all-pairs implementation (nonlinear system with a stick line)", "[pi]") {
  const Duffing duffing(0.4, 1.0, 2.0, 0.05);
  const engine::Grid grid(engine::GridSpec{-0.6, 0.6, 12, -0.6, 0.6, 12, 4});
  compare(duffing, grid, 0.25, 0.3, 6, 0.4, 5e-4);
}

TEST_CASE("PI results are bit-identical for any thread count", "[pi]") {
  const drillsim::test::pi::BaseCaseSlip system;
  using drillsim::test::pi::BaseCase;
  const engine::Grid grid(engine::GridSpec{1.0, 3.5, 100, -0.8, 0.8, 60, 4});
  const double tau = BaseCase::slip_duration / 12.0;
  std::vector<std::vector<double>> results;
  for (const std::size_t threads : {1, 2, 3}) {
    engine::PathIntegrator pi(system, grid, BaseCase::stick_line(), engine::Options{}, thread_for(threads));
    pi.start_on_line(BaseCase::leave_x, 0.051898, BaseCase::leave_time);
    for (int step = 0; step < 13; ++step) pi.step(tau);
    std::vector<double> state = pi.density();
    for (const engine::StuckMass& s : pi.stuck()) {
      state.push_back(s.x);
      state.push_back(s.mass);
    }
    results.push_back(state);
  }
  CHECK(results[0] == results[1]);
  CHECK(results[0] == results[2]);
}
