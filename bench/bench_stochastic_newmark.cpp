// Benchmarks of the chapter-5 solvers (issue 6, performance) on the seed's string (61 free DOFs, a 122 x 122
// covariance; medium load, S0 = 1e5, dt = 2e-4 s):
//  - one stochastic Newmark step (statistical linearisation + mean + covariance), as implemented: band
//    products and solves applied to the columns of P, the equivalent stiffness as a rank-one column update of
//    the fixed factorisation (Sherman-Morrison), the noise as a rank-two update;
//  - the same step written straightforwardly from eqs 5.38-5.42: the block matrices A1, A2, A3 formed with a
//    dense LU of the 2n x 2n left factor every step, P <- A1 P A1^T + A3 A3^T by dense products;
//  - Monte Carlo: the nonlinear Newmark sampler (band kernels, implicit bit solve) per sample and step, and
//    the same linear part with dense E0^-1, C and K products.
// items_per_second counts steps (SN) or sample-steps (MC): a 20 s SN run is 1e5 steps, the MC of 2000 samples
// over 20 s is 2e8 sample-steps (divided over the threads). Figures: docs/axial-torsional.md, section 10.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <algorithm>
#include <memory>
#include <thread>
#include <vector>

#include "engines/axial_torsional/bit_linearisation.hpp"
#include "engines/axial_torsional/newmark_sampler.hpp"
#include "engines/axial_torsional/stochastic_newmark.hpp"
#include "engines/axial_torsional/study.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::at;

/// The seed's study: components loaded as plugins, the static state solved (as make_study does).
struct Seed {
  std::shared_ptr<ElementModel> model =
      test::make_plugin<ElementModel>("axial_torsional_bar", {{"hook_load_factor", 0.807}});
  std::shared_ptr<BitRockLaw> law = test::make_plugin<BitRockLaw>("drag_bit");
  std::shared_ptr<FrictionLaw> friction = test::make_plugin<FrictionLaw>(
      "exponential", {{"static_coefficient", 0.30}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  std::shared_ptr<RandomInput> noise = test::make_plugin<RandomInput>("white_noise", {{"S0", 1e5}});
  BitSystem system;
  StaticState initial;
  std::unique_ptr<NewmarkStep> step;
  double dt = 2e-4;

  Seed() {
    if (!make_bit_system(*model, *law, friction.get(), system)) throw std::runtime_error("system");
    if (!solve_static_state(system, {}, initial)) throw std::runtime_error("static");
    step = std::make_unique<NewmarkStep>(system.mass, system.damping, system.stiffness, system.half_bandwidth, dt);
  }
  GaussianState state() const {
    const auto n = static_cast<Eigen::Index>(system.dofs);
    GaussianState s;
    s.mean = Eigen::VectorXd::Zero(2 * n);
    s.mean.head(n) = initial.displacement;
    s.covariance = RowMatrix::Zero(2 * n, 2 * n);
    return s;
  }
};

Seed& seed() {
  static Seed s;
  return s;
}

void BM_StochasticNewmarkStep(benchmark::State& bench) {
  Seed& s = seed();
  BitLineariser lineariser(s.system, s.system.load, {});
  StochasticNewmark scheme(*s.step, {s.system.bit_axial, 1e5});
  GaussianState state = s.state();
  EquivalentLinearSystem eq;
  for (auto _ : bench) {
    if (!lineariser(state, 0, eq) || !scheme.advance(state, eq)) bench.SkipWithError("step failed");
    benchmark::DoNotOptimize(state.covariance.data());
  }
  bench.SetItemsProcessed(bench.iterations());  // steps/s; a 20 s run is 1e5 steps
  bench.counters["steps_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_StochasticNewmarkStep)->Unit(benchmark::kMicrosecond);

/// Eqs 5.38-5.42 as written: dense block matrices and a dense LU every step, covariance by dense products.
void BM_StochasticNewmarkStepDense(benchmark::State& bench) {
  Seed& s = seed();
  BitLineariser lineariser(s.system, s.system.load, {});
  GaussianState state = s.state();
  const auto n = static_cast<Eigen::Index>(s.system.dofs);
  const Eigen::MatrixXd& M = s.system.mass;
  const Eigen::MatrixXd& C = s.system.damping;
  const double dt = s.dt;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * n, 2 * n), B = Eigen::MatrixXd::Zero(n, n);
  B(s.system.bit_axial, s.system.bit_axial) = std::sqrt(2 * 3.141592653589793 * 1e5);
  Eigen::VectorXd mean = state.mean;
  EquivalentLinearSystem eq;
  for (auto _ : bench) {
    state.mean = mean;
    state.covariance = P;
    if (!lineariser(state, 0, eq)) bench.SkipWithError("linearisation failed");
    Eigen::MatrixXd K = s.system.stiffness;
    for (const auto& [row, value] : eq.stiffness.entries) K(row, eq.stiffness.column) += value;
    Eigen::MatrixXd L(2 * n, 2 * n), R(2 * n, 2 * n), Z2 = Eigen::MatrixXd::Zero(2 * n, 2 * n),
                                                      Z3 = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    L << C + 0.5 * dt * K, M, M, -0.5 * dt * M;
    R << C - 0.5 * dt * K, M, M, 0.5 * dt * M;
    Z2.topLeftCorner(n, n).setIdentity();
    Z2.topLeftCorner(n, n) *= 0.5 * dt;
    Z2.topRightCorner(n, n) = Z2.topLeftCorner(n, n);
    Z3.topLeftCorner(n, n) = std::sqrt(dt) * B;
    Z3.bottomRightCorner(n, n) = B * dt * std::sqrt(dt) / std::sqrt(12.0);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(L);
    const Eigen::MatrixXd A1 = lu.solve(R), A2 = lu.solve(Z2), A3 = lu.solve(Z3);
    Eigen::VectorXd H(2 * n);
    H << eq.load, eq.load;
    mean = A1 * mean + A2 * H;
    P = A1 * P * A1.transpose() + A3 * A3.transpose();
    benchmark::DoNotOptimize(P.data());
  }
  bench.SetItemsProcessed(bench.iterations());  // steps/s; a 20 s run is 1e5 steps
  bench.counters["steps_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_StochasticNewmarkStepDense)->Unit(benchmark::kMicrosecond);

SamplerSettings sampler_settings(const Seed& s, std::size_t block) {
  SamplerSettings settings;
  settings.steps = 500;
  settings.record_steps = {500};
  settings.excitation = s.noise.get();
  settings.noise_dof = s.system.bit_axial;
  settings.noise = noise_intensity(*s.noise, s.dt);
  settings.seed = 1;
  settings.noise_stream = 2;
  settings.bridge_stream = 3;
  settings.block = block;
  return settings;
}

/// Monte Carlo: `range(0)` samples advanced together for 500 steps.
void BM_MonteCarloSampleStep(benchmark::State& bench) {
  Seed& s = seed();
  const SamplerSettings settings = sampler_settings(s, static_cast<std::size_t>(bench.range(0)));
  const NewmarkSampler sampler(s.system, *s.step, s.initial, settings);
  std::vector<double> out(settings.block * sampler.values_per_sample());
  for (auto _ : bench) {
    if (!sampler.run(0, settings.block, out.data())) bench.SkipWithError("sampler failed");
    benchmark::DoNotOptimize(out.data());
  }
  // sample-steps/s; 2000 samples x 20 s is 2e8 sample-steps
  bench.SetItemsProcessed(bench.iterations() * static_cast<std::int64_t>(settings.block * settings.steps));
  bench.counters["sample_steps_per_s"] = benchmark::Counter(static_cast<double>(settings.block * settings.steps),
                                                            benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloSampleStep)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

/// The same at 64 samples with the sampler's kernels at instruction-set level `range(0)` (0 baseline, 1 AVX2, 2
/// AVX-512F; sampler_kernels.hpp): what each copy is worth (the banded kernels and the normals stay at the
/// process's level). A level this CPU lacks is skipped.
void BM_MonteCarloSampleStepLevel(benchmark::State& bench) {
  Seed& s = seed();
  SamplerSettings settings = sampler_settings(s, 64);
  settings.simd_level = static_cast<SimdLevel>(bench.range(0));
  if (!simd_level_supported(settings.simd_level)) {
    bench.SkipWithError("this CPU lacks the level");
    return;
  }
  const NewmarkSampler sampler(s.system, *s.step, s.initial, settings);
  std::vector<double> out(settings.block * sampler.values_per_sample());
  for (auto _ : bench) {
    if (!sampler.run(0, settings.block, out.data())) bench.SkipWithError("sampler failed");
    benchmark::DoNotOptimize(out.data());
  }
  bench.counters["sample_steps_per_s"] = benchmark::Counter(static_cast<double>(settings.block * settings.steps),
                                                            benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloSampleStepLevel)->Arg(0)->Arg(1)->Arg(2)->ArgName("level")->Unit(benchmark::kMillisecond);

/// The same on `range(0)` threads, one block of 64 samples each (the host's default sample block): the Monte
/// Carlo's thread scaling without the host's pool. Real time, since the workers' CPU time is not the main thread's.
void BM_MonteCarloSampleStepThreads(benchmark::State& bench) {
  Seed& s = seed();
  const std::size_t threads = static_cast<std::size_t>(bench.range(0)), block = 64;
  const SamplerSettings settings = sampler_settings(s, block);
  const NewmarkSampler sampler(s.system, *s.step, s.initial, settings);
  std::vector<double> out(threads * block * sampler.values_per_sample());
  for (auto _ : bench) {
    std::vector<std::thread> pool;
    std::vector<char> failed(threads, 0);
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        failed[t] = sampler.run(t * block, block, out.data() + t * block * sampler.values_per_sample()) ? 0 : 1;
      });
    for (auto& thread : pool) thread.join();
    if (std::find(failed.begin(), failed.end(), 1) != failed.end()) bench.SkipWithError("sampler failed");
    benchmark::DoNotOptimize(out.data());
  }
  bench.counters["sample_steps_per_s"] = benchmark::Counter(static_cast<double>(threads * block * settings.steps),
                                                            benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloSampleStepThreads)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The linear part of one Monte Carlo step with dense matrices (E0^-1 precomputed): r = -dt (C v + K w), z = E0^-1 r.
void BM_MonteCarloLinearPartDense(benchmark::State& bench) {
  Seed& s = seed();
  const auto n = static_cast<Eigen::Index>(s.system.dofs);
  const Eigen::Index B = 32;
  const double dt = s.dt;
  const Eigen::MatrixXd Einv =
      (s.system.mass + 0.5 * dt * s.system.damping + 0.25 * dt * dt * s.system.stiffness).inverse();
  const Eigen::MatrixXd mC = -dt * s.system.damping, mK = -dt * s.system.stiffness;
  Eigen::MatrixXd q = s.initial.displacement.replicate(1, B), v = Eigen::MatrixXd::Random(n, B) * 1e-3, r(n, B);
  for (auto _ : bench) {
    r.noalias() = mC * v;
    r.noalias() += mK * (q + 0.5 * dt * v);
    v.noalias() += Einv * r;
    benchmark::DoNotOptimize(v.data());
  }
  bench.SetItemsProcessed(bench.iterations() * static_cast<std::int64_t>(B));  // sample-steps/s
  bench.counters["sample_steps_per_s"] =
      benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloLinearPartDense)->Unit(benchmark::kMicrosecond);

/// The same linear part with the band kernels the sampler uses.
void BM_MonteCarloLinearPartBand(benchmark::State& bench) {
  Seed& s = seed();
  const std::size_t n = s.system.dofs, B = 32;
  const double dt = s.dt;
  std::vector<double> q(n * B, 1e-3), v(n * B, 1e-3), w(n * B), r(n * B);
  for (auto _ : bench) {
    for (std::size_t k = 0; k < n * B; ++k) w[k] = q[k] + 0.5 * dt * v[k];
    s.step->damping_impulse().multiply(v.data(), r.data(), B);
    s.step->stiffness_impulse().multiply_add(w.data(), r.data(), B);
    s.step->effective_mass().solve(r.data(), B);
    for (std::size_t k = 0; k < n * B; ++k) v[k] += r[k];
    benchmark::DoNotOptimize(v.data());
  }
  bench.SetItemsProcessed(bench.iterations() * static_cast<std::int64_t>(B));  // sample-steps/s
  bench.counters["sample_steps_per_s"] =
      benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MonteCarloLinearPartBand)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
