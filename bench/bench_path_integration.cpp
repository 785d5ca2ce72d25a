// Benchmarks of the path-integration engine (issue 4): the seed's 14-point PI of the chapter-4 base case
// (t0..t13: 13 steps of T_slip / 12 on the 200 x 120 grid, 4 x 4 Gauss points per cell) with the point start
// (deterministic mu1) and the Gaussian start (random mu1), on one and two threads; the same with a nonlinear
// (velocity-weakening) slip law; and the straightforward implementation of the same method (every source
// against every node, the transition recomputed per source) against the windowed one on a grid small enough
// for the all-pairs version to finish, with the pair count that sets its cost on the full grid.
//
// Build (bench/CMakeLists.txt): bench/bench_path_integration.cmake adds the engine sources
//   engines/path_integration/{grid,transition,path_integrator}.cpp
// include directories ${PROJECT_SOURCE_DIR} and ${PROJECT_SOURCE_DIR}/tests; libraries as every benchmark
// (drillsim_host, benchmark::benchmark).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/path_integrator.hpp"
#include "pi/pi_test_support.hpp"

namespace {

namespace engine = drillsim::path_integration;
using drillsim::test::pi::BaseCase;
using drillsim::test::pi::BaseCaseSlip;

/// The base case's slip law with velocity-weakening friction in place of Coulomb's: f_k(u) = f_c + (f_s - f_c)
/// e^{-g u} (eq 3.8 in dimensionless form, g = gamma 2 pi omega_n with gamma = 0.3 s/rad), a nonlinear drift.
class WeakeningSlip final : public engine::System {
 public:
  void drift(const engine::DriftBlock& b) const override {
    constexpr double f_c = 1.089973, f_s = 1.557104, f_a = 1.179625, g = 0.3 * 6.283185307179586 * 3.130319;
    const double force = f_a + BaseCase::f0 * std::sin(BaseCase::omega_1 * b.time);
    for (std::size_t i = 0; i < b.count; ++i) {
      const double u = std::max(BaseCase::stick_speed - b.v[i], 0.0);
      const double weakening = (f_s - f_c) * std::exp(-g * u);
      b.acceleration[i] = force + f_c + weakening - BaseCase::c * b.v[i] - b.x[i];
      if (b.d_dx != nullptr) b.d_dx[i] = -1.0;
      if (b.d_dv != nullptr) b.d_dv[i] = g * weakening - BaseCase::c;  // d/dv = -d/du
    }
  }
  double noise_intensity() const override { return BaseCase::G(); }
};

constexpr int slip_steps = 13;  // t0 -> t13: the seed's 14-point PI

engine::GridSpec seed_grid() { return {1.0, 3.5, 200, -0.8, 0.8, 120, 4}; }

/// t0 -> t13: stuck at x0 - omega~ Delta (a point, or N(x0, 0.0519) along the line), released at t1, 12 slip
/// steps. Returns the sources integrated (node-steps).
std::size_t run_slip_stage(const engine::System& system, const engine::Grid& grid, double spread,
                           engine::Options options, engine::ParallelFor parallel) {
  const double delta = BaseCase::slip_duration / 12.0;
  engine::PathIntegrator pi(system, grid, BaseCase::stick_line(), options, std::move(parallel));
  std::vector<engine::StuckMass> start;
  if (spread == 0.0) {
    start.push_back({BaseCase::leave_x - BaseCase::stick_speed * delta, 1.0, BaseCase::leave_x});
  } else {
    for (std::size_t a = 0; a < grid.x_nodes(); ++a) {
      const double z = (grid.x()[a] - BaseCase::leave_x) / spread;
      if (std::abs(z) <= 4.0)
        start.push_back(
            {grid.x()[a] - BaseCase::stick_speed * delta, grid.wx()[a] * std::exp(-0.5 * z * z), grid.x()[a]});
    }
  }
  pi.start_stuck(start, BaseCase::leave_time - delta);
  std::size_t sources = 0;
  for (int step = 0; step < slip_steps; ++step) sources += pi.step(delta).sources;
  return sources;
}

/// PI steps per second for the suite's table; sources (node-steps) per second for the roofline of
/// docs/performance.md, whose flop and byte counts are per source and target node.
void set_rates(benchmark::State& state, std::size_t sources) {
  state.counters["node_steps"] = static_cast<double>(sources);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(slip_steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["node_steps_per_s"] =
      benchmark::Counter(static_cast<double>(sources), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BaseCase(benchmark::State& state) {
  const BaseCaseSlip system;
  const engine::Grid grid(seed_grid());
  const double spread = state.range(0) == 0 ? 0.0 : 0.051898;
  const auto threads = static_cast<std::size_t>(state.range(1));
  std::size_t sources = 0;
  for (auto _ : state) sources = run_slip_stage(system, grid, spread, {}, drillsim::test::pi::thread_for(threads));
  set_rates(state, sources);
  state.SetLabel(spread == 0.0 ? "point start (deterministic mu1)" : "Gaussian start (random mu1)");
}
BENCHMARK(BM_BaseCase)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"random_mu1", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Nonlinear(benchmark::State& state) {
  const WeakeningSlip system;
  const engine::Grid grid(seed_grid());
  const auto threads = static_cast<std::size_t>(state.range(0));
  std::size_t sources = 0;
  for (auto _ : state) sources = run_slip_stage(system, grid, 0.0, {}, drillsim::test::pi::thread_for(threads));
  set_rates(state, sources);
  state.SetLabel("velocity-weakening friction: short-time Gaussian, per-source RK4");
}
BENCHMARK(BM_Nonlinear)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// Windowed against all pairs on a 40 x 24 grid over the same x, v ranges (15,360 nodes), one thread.
void BM_SmallGrid(benchmark::State& state) {
  const BaseCaseSlip system;
  const engine::Grid grid(engine::GridSpec{1.0, 3.5, 40, -0.8, 0.8, 24, 4});
  engine::Options options;
  options.kernel = state.range(0) == 0 ? engine::Options::Kernel::windowed : engine::Options::Kernel::all_pairs;
  std::size_t sources = 0;
  for (auto _ : state) sources = run_slip_stage(system, grid, 0.051898, options, engine::serial_for());
  set_rates(state, sources);
  // The all-pairs cost is sources x nodes kernel evaluations; on the seed's grid that is ~1e10 per slip stage
  // for this support and 1.5e11 per step for a density filling the grid.
  state.counters["pairs"] = static_cast<double>(sources) * static_cast<double>(grid.node_count());
  state.SetLabel(state.range(0) == 0 ? "windowed" : "all pairs (straightforward)");
}
BENCHMARK(BM_SmallGrid)->Arg(0)->Arg(1)->ArgName("all_pairs")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
