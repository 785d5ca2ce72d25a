// Benchmarks of the single-DOF stick-slip Monte Carlo (seed chapter 4, docs/performance.md): the base case,
// 10,000 samples over 20 stick-slip periods with white noise on the kinetic friction, at the solver's default
// step (0.006 s, omega_n dt = 0.0188).
//   BM_SolverBaseCase      the stick_slip_monte_carlo plugin end to end (reference cycle, Monte Carlo,
//                          densities and statistics) on a 2-thread study context;
//   BM_SolverShippedStep   the same at the shipped config's step (0.0015 s), stick_line_crossings off and on;
//   BM_Blocked/threads     the Monte Carlo kernel alone: blocks of 512 samples, one virtual call per block per
//                          step for the noise and the laws;
//   BM_Scalar              the same method one sample at a time (one virtual call per sample per step), the
//                          straightforward implementation, on 1,000 samples (time scales with the count);
//   BM_NoiseDraw           the white_noise plugin's draws alone, for the same number of values;
//   BM_Normals/level       the SDK's vectorised normals (drillsim/random_block.hpp) at each instruction-set
//                          level (0 SSE2, 1 AVX2, 2 AVX-512F; skipped where the CPU lacks it), blocks of 512;
//   BM_NormalsScalarHelper the SDK's scalar standard_normals_across_samples, the same count.
// No MinTime here, so that --benchmark_min_time applies (bench/run_suite.sh: 2 s, or 0.01 s with --quick).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <functional>
#include <map>
#include <thread>
#include <vector>

#include "engines/stick_slip/block_simulation.hpp"
#include "engines/stick_slip/reference_cycle.hpp"
#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;

constexpr double time_step = 0.006;  // s, the solver's default
constexpr int periods = 20;

struct Setup {
  Components base = base_case();
  std::shared_ptr<drillsim::RandomInput> noise =
      drillsim::test::make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}});
  double dt = time_step * base.system->natural_frequency;
  drillsim::sdof::ReferenceCycle cycle = [&] {
    drillsim::sdof::CycleSearch search;
    search.dt = dt;
    return drillsim::sdof::find_reference_cycle(*base.system, search);
  }();
  std::uint64_t steps = static_cast<std::uint64_t>(std::ceil(periods * cycle.period / dt));

  drillsim::sdof::NoiseSource source() const {
    drillsim::sdof::NoiseSource s;
    s.process = noise.get();
    s.seed = 1;
    s.stream = 2;
    s.draw_step = dt;
    return s;
  }

  /// Samples [first, first + count) in blocks of `block`, from the leave point of the reference cycle.
  void simulate(std::uint64_t first, std::size_t count, std::size_t block) const {
    for (std::size_t begin = 0; begin < count; begin += block) {
      const std::size_t n = std::min(block, count - begin);
      drillsim::sdof::BlockSimulation sim(*base.system, source(), first + begin, n, nullptr, dt, cycle.leave_time, 130);
      for (std::size_t i = 0; i < n; ++i) sim.start_in_slip(i, cycle.leave_x, base.system->stick_speed, 1, false);
      if (!sim.initialise() || !sim.advance(steps)) throw std::runtime_error("simulation failed");
      benchmark::DoNotOptimize(sim.x(0));
    }
  }
};

const Setup& setup() {
  static const Setup instance;
  return instance;
}

/// Sample-steps per second (the unit of the roofline in docs/performance.md) and whole samples per second.
void set_rates(benchmark::State& state, std::size_t samples, std::uint64_t steps) {
  state.counters["sample_steps_per_s"] =
      benchmark::Counter(static_cast<double>(samples * steps), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Blocked(benchmark::State& state) {
  const Setup& s = setup();
  const auto threads = static_cast<std::size_t>(state.range(0));
  const std::size_t samples = 10000;
  for (auto _ : state) {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        const std::size_t begin = samples * t / threads, end = samples * (t + 1) / threads;
        s.simulate(begin, end - begin, 512);
      });
    for (auto& thread : pool) thread.join();
  }
  set_rates(state, samples, s.steps);
}
BENCHMARK(BM_Blocked)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Scalar(benchmark::State& state) {
  const Setup& s = setup();
  const std::size_t samples = 1000;
  for (auto _ : state) s.simulate(0, samples, 1);
  set_rates(state, samples, s.steps);
}
BENCHMARK(BM_Scalar)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NoiseDraw(benchmark::State& state) {
  const Setup& s = setup();
  const std::size_t samples = 10000, block = 512;
  std::vector<double> values(block);
  for (auto _ : state) {
    for (std::size_t begin = 0; begin < samples; begin += block)
      for (std::uint64_t step = 0; step < s.steps; ++step) {
        drillsim::RandomRequest request;
        request.seed = 1;
        request.stream = 2;
        request.first_sample = begin;
        request.sample_count = std::min(block, samples - begin);
        request.step = step;
        request.dt = s.dt;
        request.values = values.data();
        benchmark::DoNotOptimize(s.noise->draw(request));
      }
  }
  state.counters["values_per_s"] =
      benchmark::Counter(static_cast<double>(samples * s.steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_NoiseDraw)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Normals(benchmark::State& state) {
  const auto level = static_cast<drillsim::SimdLevel>(state.range(0));
  if (!drillsim::simd_level_supported(level)) {
    state.SkipWithError("this CPU lacks the level");
    return;
  }
  state.SetLabel(drillsim::simd_level_name(level));
  const std::size_t block = 512, blocks = 64;
  std::vector<double> values(block);
  std::uint64_t step = 0;
  for (auto _ : state) {
    for (std::size_t b = 0; b < blocks; ++b)
      drillsim::fill_standard_normals(level, {1, 2, b * block, step}, block, values.data());
    benchmark::DoNotOptimize(values.data());
    ++step;
  }
  state.counters["values_per_s"] =
      benchmark::Counter(static_cast<double>(block * blocks), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(block * blocks), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Normals)->DenseRange(0, 2)->ArgName("level")->Unit(benchmark::kMicrosecond)->UseRealTime();

/// The same values' count from the scalar helper white_noise used before (Philox4x64-10, scalar Box-Muller,
/// four samples per Philox call), for the comparison in docs/performance.md.
void BM_NormalsScalarHelper(benchmark::State& state) {
  const std::size_t block = 512, blocks = 64;
  std::vector<double> values(block);
  std::uint64_t step = 0;
  for (auto _ : state) {
    for (std::size_t b = 0; b < blocks; ++b)
      drillsim::standard_normals_across_samples({1, 2, b * block, step}, block, values.data());
    benchmark::DoNotOptimize(values.data());
    ++step;
  }
  state.counters["values_per_s"] =
      benchmark::Counter(static_cast<double>(block * blocks), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_NormalsScalarHelper)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// The FakeStudy of the tests with map_samples on two threads.
class TwoThreadStudy final : public drillsim::StudyContext {
 public:
  FakeStudy inner;
  const drillsim::ParameterSet& parameters() const noexcept override { return inner.parameters(); }
  drillsim::Plugin* component(const std::string& role) const noexcept override { return inner.component(role); }
  std::vector<std::pair<std::string, drillsim::Plugin*>> components(const std::string& role) const override {
    return inner.components(role);
  }
  std::uint64_t stream(const std::string& role) const noexcept override { return inner.stream(role); }
  std::uint64_t seed() const noexcept override { return inner.seed(); }
  std::size_t threads() const noexcept override { return 2; }
  const std::string& case_name() const noexcept override { return inner.case_name(); }
  drillsim::Status map_samples(std::uint64_t count, std::size_t width, const drillsim::SampleKernel& kernel,
                               std::vector<double>& out) override {
    out.assign(count * width, 0.0);
    drillsim::Status status[2];
    std::thread worker([&] {
      status[1] = kernel(count / 2, static_cast<std::size_t>(count - count / 2), out.data() + count / 2 * width);
    });
    status[0] = kernel(0, static_cast<std::size_t>(count / 2), out.data());
    worker.join();
    return !status[0] ? status[0] : status[1];
  }
  void parallel_for(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) override {
    body(0, count);
  }
  drillsim::ResultSink& results() noexcept override { return inner.results(); }
  void progress(const std::string&, double) noexcept override {}
  bool stop_requested() const noexcept override { return false; }
  void warn(const std::string& message) override { inner.warn(message); }
};

/// The solver on the base case with `parameters` (samples and cycles always the base case's), 2 threads.
void run_solver_base_case(benchmark::State& state, std::map<std::string, drillsim::Value> parameters) {
  const Setup& s = setup();
  parameters["samples"] = std::int64_t{10000};
  parameters["cycles"] = std::int64_t{periods};
  auto solver = drillsim::test::make_plugin<drillsim::Solver>("stick_slip_monte_carlo", parameters);
  for (auto _ : state) {
    TwoThreadStudy study;
    study.inner.single["model"] = s.base.model;
    study.inner.single["bit_rock"] = s.base.bit;
    study.inner.single["friction"] = s.base.friction;
    study.inner.random.emplace_back("kinetic_friction", s.noise);
    if (!solver->run(study)) state.SkipWithError("solver failed");
  }
  // Whole samples (20 periods each, plus the solver's reference cycle and statistics), as drillsim's runs count them.
  state.counters["samples_per_s"] = benchmark::Counter(10000.0, benchmark::Counter::kIsIterationInvariantRate);
}

/// At the solver's default step, 0.006 s: the step issue 15's 0.15 s target is defined on.
void BM_SolverBaseCase(benchmark::State& state) { run_solver_base_case(state, {}); }
BENCHMARK(BM_SolverBaseCase)->Unit(benchmark::kMillisecond)->UseRealTime();

/// At the step configs/ch4_sdof_stick_slip.toml ships since #19, 0.0015 s (4x the steps of BM_SolverBaseCase),
/// with its stick_line_crossings off (0) or on (1, the shipped setting: bridge entries and the reflection at u = 0).
void BM_SolverShippedStep(benchmark::State& state) {
  run_solver_base_case(state, {{"time_step", 0.0015}, {"stick_line_crossings", state.range(0) != 0}});
}
BENCHMARK(BM_SolverShippedStep)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("stick_line_crossings")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
