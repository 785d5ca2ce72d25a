// Benchmarks of the torsional FEM Monte Carlo (issue 5, seed chapter 3): the seed's string (30 elements),
// dt = 2e-4 s, exponential friction and white-noise bit torque S0 = 15 at 10 rad/s.
//
//   BM_block_run/<samples>        the solver's block kernel (banded central difference, structure of arrays,
//                                 stick/slip, bit law, noise) for 1 s of simulated time; the per-sample-step
//                                 time extrapolates to the 200-sample, 190 s run (counter time_per_sample_step)
//   BM_two_threads                200 samples in two blocks of 100 on two threads, 1 s simulated: x 190 is the
//                                 full run's wall time on 2 cores
//   BM_integrator_only/<samples>  predict + complete of the banded integrator alone (no law, no noise)
//   BM_white_noise_draw/<samples> the white_noise plugin's draw of one step for a block
//   BM_dense_per_sample           the literal recursion q+ = dt^2 N1 T + N2 q + N3 q- (eqs 3.13-3.16) with dense
//                                 30 x 30 N1, N2, N3, one sample at a time, same bit law and noise
// Numbers and the commands that produced them: docs/torsional-fem.md (performance) and docs/performance.md.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <thread>
#include <vector>

#include "plugins/solvers/torsional_monte_carlo/block_run.hpp"
#include "plugins/solvers/torsional_monte_carlo/string_setup.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace torsional = drillsim::torsional;

struct SeedCase {
  std::shared_ptr<drillsim::ElementModel> model = make_plugin<drillsim::ElementModel>("torsional_bar");
  std::shared_ptr<drillsim::BitRockLaw> bit = make_plugin<drillsim::BitRockLaw>(
      "harmonic_cutting",
      {{"mean_torque", 2.0e4}, {"harmonic_amplitude", 5.0e3}, {"cutters", std::int64_t{3}}, {"bit_radius", 0.22}});
  std::shared_ptr<drillsim::FrictionLaw> friction = make_plugin<drillsim::FrictionLaw>(
      "exponential",
      {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}, {"stick_tolerance", 0.01}});
  std::shared_ptr<drillsim::RandomInput> noise =
      make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 15.0}, {"unit", std::string("N m")}});
  std::shared_ptr<drillsim::Solver> integrator = make_plugin<drillsim::Solver>("central_difference");
  torsional::StringSetup setup =
      torsional::make_setup(*model, bit.get(), friction.get(), noise.get(), nullptr,
                            dynamic_cast<drillsim::TimeIntegrator&>(*integrator), 2e-4, 20261214, true);
  // Simulated time per benchmark iteration: 20 s from rest, the first 3 s in stick and then the limit cycle with
  // its stick fraction of 0.19, so the cost per step is close to the 190 s run's (the noise is not drawn while
  // every sample sticks).
  static constexpr double span = 20.0;

  torsional::RunOptions options() const {
    torsional::RunOptions o;
    o.steps = 100000;
    o.output_stride = 100;
    o.output_count = 1001;
    o.analysis_start = 10.0;
    o.leave_reference = 15.0;
    return o;
  }
};

const SeedCase& seed_case() {
  static const SeedCase c;
  return c;
}

void BM_block_run(benchmark::State& state) {
  const SeedCase& c = seed_case();
  const auto samples = static_cast<std::size_t>(state.range(0));
  const torsional::RunOptions options = c.options();
  std::vector<double> out(samples * torsional::values_per_sample(options));
  for (auto _ : state) {
    const drillsim::Status status = torsional::run_block(c.setup, options, 0, samples, true, out.data());
    if (!status) state.SkipWithError(status.message().c_str());
    benchmark::DoNotOptimize(out.data());
  }
  const double sample_steps = static_cast<double>(samples) * static_cast<double>(options.steps);
  state.counters["time_per_sample_step"] =
      benchmark::Counter(sample_steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["sample_steps_per_s"] =
      benchmark::Counter(sample_steps, benchmark::Counter::kIsIterationInvariantRate);
}
// Real time, as BM_two_threads, so that the two rates give the thread speed-up.
BENCHMARK(BM_block_run)->Arg(64)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_two_threads(benchmark::State& state) {
  const SeedCase& c = seed_case();
  const torsional::RunOptions options = c.options();
  const std::size_t values = torsional::values_per_sample(options);
  std::vector<double> out(200 * values);
  for (auto _ : state) {
    std::thread other([&] { (void)torsional::run_block(c.setup, options, 100, 100, true, out.data() + 100 * values); });
    (void)torsional::run_block(c.setup, options, 0, 100, true, out.data());
    other.join();
    benchmark::DoNotOptimize(out.data());
  }
  // Wall time of the 190 s run: this iteration's wall time (20 s simulated) times 190 / 20.
  state.counters["full_run_estimate"] = benchmark::Counter(
      SeedCase::span / 190.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["sample_steps_per_s"] =
      benchmark::Counter(200.0 * static_cast<double>(options.steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_two_threads)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_integrator_only(benchmark::State& state) {
  const SeedCase& c = seed_case();
  const auto samples = static_cast<std::size_t>(state.range(0));
  std::unique_ptr<drillsim::IntegratorBlock> block;
  (void)c.setup.plan->make_block(samples, block);
  std::vector<double> q(30 * samples, 0.0), v(30 * samples, 10.0), forces(samples, 3.8e4);
  block->start(q.data(), v.data(), nullptr);
  for (auto _ : state) {
    block->predict(nullptr);
    benchmark::DoNotOptimize(block->free_velocity(0));
    block->complete(forces.data());
  }
  state.counters["time_per_sample_step"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["sample_steps_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_integrator_only)->Arg(8)->Arg(15)->Arg(16)->Arg(25)->Arg(32)->Arg(64)->Arg(100);

void BM_white_noise_draw(benchmark::State& state) {
  const SeedCase& c = seed_case();
  const auto samples = static_cast<std::size_t>(state.range(0));
  std::vector<double> values(samples);
  drillsim::RandomRequest request;
  request.seed = 20261214;
  request.stream = drillsim::stream_id("random.bit_torque");
  request.sample_count = samples;
  request.dt = 2e-4;
  request.values = values.data();
  for (auto _ : state) {
    ++request.step;
    (void)c.noise->draw(request);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["time_per_value"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["values_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_white_noise_draw)->Arg(100);

// The straightforward implementation: eqs 3.13-3.16 with dense matrices, one sample at a time, the bit torque
// evaluated explicitly at the velocity of eq 3.10 from the previous two steps, stick as the tolerance band of
// eq 3.7 with the bit's speed reset to the rock's.
void BM_dense_per_sample(benchmark::State& state) {
  const SeedCase& c = seed_case();
  const drillsim::StructuralSystem& s = c.setup.system;
  const double dt = 2e-4, omega = 10.0, e = 0.01;
  const Eigen::MatrixXd N1 = (s.mass + 0.5 * dt * s.damping).inverse();
  const Eigen::MatrixXd N2 = N1 * (2.0 * s.mass - dt * dt * s.stiffness);
  const Eigen::MatrixXd N3 = N1 * (0.5 * dt * s.damping - s.mass);
  const Eigen::VectorXd n1_bit = N1.col(29) * dt * dt;
  const std::size_t steps = 5000;
  for (auto _ : state) {
    // Three rotating buffers q_{k-1}, q_k, q_{k+1} (indices, not swaps).
    std::array<Eigen::VectorXd, 3> buffer{Eigen::VectorXd::Constant(30, -omega * dt), Eigen::VectorXd::Zero(30),
                                          Eigen::VectorXd::Zero(30)};
    double noise = 0.0;
    for (std::size_t k = 0; k < steps; ++k) {
      const Eigen::VectorXd& q_old = buffer[k % 3];
      const Eigen::VectorXd& q = buffer[(k + 1) % 3];
      Eigen::VectorXd& next = buffer[(k + 2) % 3];
      const double t = static_cast<double>(k) * dt;
      const double u = omega - (q(29) - q_old(29)) / dt;
      double speed = std::abs(u) <= e ? 0.0 : u, torque = 0.0, slope = 0.0, capacity = 0.0, weight = 4e5;
      const std::uint8_t stuck = std::abs(u) <= e ? 1 : 0;
      drillsim::BitRockRequest r;
      r.count = 1;
      r.time = t;
      r.top_speed = omega;
      r.angular_velocity = &speed;
      r.sticking = &stuck;
      r.friction = c.friction.get();
      r.applied_weight_on_bit = &weight;
      r.torque_on_bit = &torque;
      r.torque_on_bit_speed_slope = &slope;
      r.static_torque_capacity = &capacity;
      (void)c.bit->evaluate(r);
      drillsim::RandomRequest n;
      n.seed = 20261214;
      n.stream = drillsim::stream_id("random.bit_torque");
      n.sample_count = 1;
      n.step = k;
      n.dt = dt;
      n.values = &noise;
      (void)c.noise->draw(n);
      next.noalias() = N2 * q;
      next.noalias() += N3 * q_old;
      next += n1_bit * (torque + noise);
    }
    benchmark::DoNotOptimize(buffer[0].data());
  }
  state.counters["time_per_sample_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["sample_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_dense_per_sample)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
