// Benchmarks of the soft-string torque and drag model (issue 3): one deterministic S-well profile at 1 m
// elements, 20,000 Monte Carlo samples at the seed's discretisation (30 m curves, one element per straight
// section: 33 elements), on one and on two threads, and a straightforward scalar implementation of the
// same model for the ratio.
//
// Build: bench/CMakeLists.txt with the extra sources in bench/bench_torque_drag.cmake.
#include <benchmark/benchmark.h>

#include <cmath>
#include <drillsim/random.hpp>
#include <drillsim/random_block.hpp>
#include <thread>
#include <vector>

#include "engines/well/discretisation.hpp"
#include "engines/well/section_builder.hpp"
#include "plugins/drag/soft_string/soft_string_kernel.hpp"

namespace {

namespace well = drillsim::well;

struct SWell {
  well::Trajectory trajectory;
  well::Drillstring string;
  well::Elements elements;
  drillsim::DragGeometry geometry;

  SWell(double element_length, bool split_straight)
      : trajectory(well::build_sections(well::s_well_sections(300, 3, 45, 300, 3, 200, 0)), "bench"),
        string(
            {
                {"dc", "drill_collar", 0.2286, 0.0762, std::nan(""), 200.0},
                {"dp", "drill_pipe", 0.127, 0.095, std::nan(""), std::nan("")},
            },
            well::Fluids{7850.0, 1300.0, 9.80665}, trajectory.total_depth(), std::nan("")),
        elements(well::discretise(trajectory, string, element_length, split_straight)) {
    geometry.element_count = elements.count;
    geometry.length = elements.length.data();
    geometry.inclination_lower = elements.inclination_lower.data();
    geometry.inclination_upper = elements.inclination_upper.data();
    geometry.azimuth_lower = elements.azimuth_lower.data();
    geometry.azimuth_upper = elements.azimuth_upper.data();
    geometry.buoyed_unit_weight = elements.buoyed_unit_weight.data();
    geometry.outer_diameter = elements.outer_diameter.data();
  }
};

/// Strategy-1 friction N(0.22, 0.02) per element, drawn as the gaussian plugin draws it with generator =
/// "block" (what the ch6 configs use): one block-generator call per element over the block's samples, then
/// the scatter into the request's sample-major layout. `normals` holds `count` doubles.
void draw_friction(std::uint64_t first, std::size_t count, std::size_t elements, double* normals, double* mu) {
  for (std::size_t e = 0; e < elements; ++e) {
    drillsim::fill_standard_normals({20261214, drillsim::stream_id("random.friction"), first, e}, count, normals);
    for (std::size_t i = 0; i < count; ++i) mu[i * elements + e] = 0.22 + 0.02 * normals[i];
  }
}

/// The same law with generator = "scalar" (the gaussian plugin's default): one Philox4x64 call per key.
void draw_friction_scalar(std::uint64_t first, std::size_t count, std::size_t elements, double* mu) {
  for (std::size_t e = 0; e < elements; ++e) {
    drillsim::VariateKey key{20261214, drillsim::stream_id("random.friction"), first, e};
    for (std::size_t i = 0; i < count; ++i, ++key.sample)
      mu[i * elements + e] = 0.22 + 0.02 * drillsim::standard_normal(key);
  }
}

/// The model as one would first write it: one sample at a time, the trigonometry redone per sample.
void scalar_hoisting(const drillsim::DragGeometry& g, std::size_t samples, const double* mu, double* tension) {
  const std::size_t n = g.element_count;
  for (std::size_t s = 0; s < samples; ++s) {
    double force = 0.0;
    tension[s * (n + 1)] = 0.0;
    for (std::size_t e = 0; e < n; ++e) {
      const double a1 = g.inclination_lower[e], a2 = g.inclination_upper[e];
      const double abar = 0.5 * (a1 + a2);
      const double dphi = std::remainder(g.azimuth_upper[e] - g.azimuth_lower[e], 2.0 * M_PI);
      const double w = g.buoyed_unit_weight[e], l = g.length[e];
      const double t1x = std::sin(a1) * std::cos(g.azimuth_lower[e]), t1y = std::sin(a1) * std::sin(g.azimuth_lower[e]);
      const double t2x = std::sin(a2) * std::cos(g.azimuth_upper[e]), t2y = std::sin(a2) * std::sin(g.azimuth_upper[e]);
      const double dz = std::cos(a2) - std::cos(a1);
      const double beta =
          2.0 * std::asin(0.5 * std::sqrt((t2x - t1x) * (t2x - t1x) + (t2y - t1y) * (t2y - t1y) + dz * dz));
      const double rf = beta < 1e-4 ? 1.0 + beta * beta / 12.0 : 2.0 / beta * std::tan(0.5 * beta);
      const double tvd = 0.5 * l * (std::cos(a1) + std::cos(a2)) * rf;
      const double normal = std::sqrt(std::pow(force * dphi * std::sin(abar), 2) +
                                      std::pow(force * (a2 - a1) + w * l * std::sin(abar), 2));
      force += w * tvd + mu[s * n + e] * normal;
      tension[s * (n + 1) + e + 1] = force;
    }
  }
}

void BM_deterministic_profile_1m(benchmark::State& state) {
  const SWell w(1.0, true);
  std::vector<double> mu(w.elements.count, 0.22), tension(w.elements.count + 1), torque(w.elements.count + 1);
  drillsim::DragRequest r;
  r.geometry = &w.geometry;
  r.sample_count = 1;
  r.friction = mu.data();
  r.tension = tension.data();
  r.torque = torque.data();
  for (auto _ : state) {
    benchmark::DoNotOptimize(drillsim::drag::evaluate_soft_string(r, {}));
    benchmark::ClobberMemory();
  }
  state.counters["elements"] = static_cast<double>(w.elements.count);
  state.counters["profiles_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["element_samples_per_s"] =
      benchmark::Counter(static_cast<double>(w.elements.count), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_deterministic_profile_1m)->Unit(benchmark::kMicrosecond);

constexpr std::size_t mc_samples = 20000;

// Samples per second for the suite's table; element-samples per second for the roofline of docs/performance.md,
// whose flop and byte counts are per element and sample.
void set_sample_rates(benchmark::State& state, std::size_t elements) {
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(mc_samples), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["element_samples_per_s"] =
      benchmark::Counter(static_cast<double>(mc_samples * elements), benchmark::Counter::kIsIterationInvariantRate);
}

/// Random draws plus drag, in blocks of 256 samples (as map_samples hands them out), on `threads` threads.
template <bool block_generator>
void monte_carlo(const SWell& w, std::size_t threads, std::vector<double>& tension) {
  const std::size_t n = w.elements.count, block = 256;
  const std::size_t blocks = (mc_samples + block - 1) / block;
  auto worker = [&](std::size_t t) {
    std::vector<double> mu(block * n), normals(block);
    for (std::size_t b = t; b < blocks; b += threads) {
      const std::size_t first = b * block, count = std::min(block, mc_samples - first);
      if constexpr (block_generator)
        draw_friction(first, count, n, normals.data(), mu.data());
      else
        draw_friction_scalar(first, count, n, mu.data());
      drillsim::DragRequest r;
      r.geometry = &w.geometry;
      r.sample_count = count;
      r.friction = mu.data();
      r.tension = tension.data() + first * (n + 1);
      drillsim::drag::evaluate_soft_string(r, {});
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
}

template <bool block_generator>
void monte_carlo_benchmark(benchmark::State& state) {
  const SWell w(30.0, false);
  std::vector<double> tension(mc_samples * (w.elements.count + 1));
  for (auto _ : state) {
    monte_carlo<block_generator>(w, static_cast<std::size_t>(state.range(0)), tension);
    benchmark::ClobberMemory();
  }
  state.counters["elements"] = static_cast<double>(w.elements.count);
  set_sample_rates(state, w.elements.count);
}

/// The suite's row (issue 15): friction from the block generator, as the ch6 configs draw it.
void BM_monte_carlo_20000_seed_elements(benchmark::State& state) { monte_carlo_benchmark<true>(state); }
BENCHMARK(BM_monte_carlo_20000_seed_elements)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The same with the scalar generator (the row's number before issue 15), for the ratio in one run.
void BM_monte_carlo_scalar_draws_20000_seed_elements(benchmark::State& state) { monte_carlo_benchmark<false>(state); }
BENCHMARK(BM_monte_carlo_scalar_draws_20000_seed_elements)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_drag_only_20000_seed_elements(benchmark::State& state) {
  const SWell w(30.0, false);
  const std::size_t n = w.elements.count;
  std::vector<double> mu(mc_samples * n), tension(mc_samples * (n + 1));
  draw_friction_scalar(0, mc_samples, n, mu.data());
  drillsim::DragRequest r;
  r.geometry = &w.geometry;
  r.sample_count = mc_samples;
  r.friction = mu.data();
  r.tension = tension.data();
  for (auto _ : state) {
    benchmark::DoNotOptimize(drillsim::drag::evaluate_soft_string(r, {}));
    benchmark::ClobberMemory();
  }
  set_sample_rates(state, n);
}
BENCHMARK(BM_drag_only_20000_seed_elements)->Unit(benchmark::kMillisecond);

void BM_scalar_reference_drag_only_20000_seed_elements(benchmark::State& state) {
  const SWell w(30.0, false);
  const std::size_t n = w.elements.count;
  std::vector<double> mu(mc_samples * n), tension(mc_samples * (n + 1));
  draw_friction_scalar(0, mc_samples, n, mu.data());
  for (auto _ : state) {
    scalar_hoisting(w.geometry, mc_samples, mu.data(), tension.data());
    benchmark::ClobberMemory();
  }
  set_sample_rates(state, n);
}
BENCHMARK(BM_scalar_reference_drag_only_20000_seed_elements)->Unit(benchmark::kMillisecond);

void BM_scalar_reference_profile_1m(benchmark::State& state) {
  const SWell w(1.0, true);
  std::vector<double> mu(w.elements.count, 0.22), tension(w.elements.count + 1);
  for (auto _ : state) {
    scalar_hoisting(w.geometry, 1, mu.data(), tension.data());
    benchmark::ClobberMemory();
  }
  state.counters["profiles_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["element_samples_per_s"] =
      benchmark::Counter(static_cast<double>(w.elements.count), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_scalar_reference_profile_1m)->Unit(benchmark::kMicrosecond);

void BM_draws_only_20000_seed_elements(benchmark::State& state) {
  const SWell w(30.0, false);
  std::vector<double> mu(mc_samples * w.elements.count), normals(mc_samples);
  for (auto _ : state) {
    draw_friction(0, mc_samples, w.elements.count, normals.data(), mu.data());
    benchmark::ClobberMemory();
  }
  state.counters["values_per_s"] = benchmark::Counter(static_cast<double>(mc_samples * w.elements.count),
                                                      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_draws_only_20000_seed_elements)->Unit(benchmark::kMillisecond);

void BM_scalar_draws_only_20000_seed_elements(benchmark::State& state) {
  const SWell w(30.0, false);
  std::vector<double> mu(mc_samples * w.elements.count);
  for (auto _ : state) {
    draw_friction_scalar(0, mc_samples, w.elements.count, mu.data());
    benchmark::ClobberMemory();
  }
  state.counters["values_per_s"] = benchmark::Counter(static_cast<double>(mc_samples * w.elements.count),
                                                      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_scalar_draws_only_20000_seed_elements)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
