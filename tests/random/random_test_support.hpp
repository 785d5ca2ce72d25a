// Helpers shared by the random-input tests: drawing blocks and paths, sample statistics with their standard
// errors, the Kolmogorov-Smirnov statistic, and reading a plugin's exported schema.
#pragma once

#include <algorithm>
#include <boost/dll/shared_library.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <drillsim/sdk.hpp>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/plugin_fixture.hpp"

namespace drillsim::test::random {

inline constexpr double pi = 3.141592653589793238462643383280;

/// Prints measured statistics when DRILLSIM_RANDOM_REPORT is set (the numbers quoted in reports).
inline void report(const std::string& line) {
  if (std::getenv("DRILLSIM_RANDOM_REPORT") != nullptr) std::printf("[random] %s\n", line.c_str());
}

inline std::shared_ptr<RandomInput> make(const std::string& name, const std::map<std::string, Value>& given) {
  return make_plugin<RandomInput>(name, given);
}

/// values[step][sample] for samples [0, samples) and steps [0, steps), drawn in blocks of `block` samples,
/// each step's blocks in order; dts[k] is the step length used for step k (the last one repeats).
inline std::vector<std::vector<double>> draw_paths(const RandomInput& input, std::uint64_t seed, std::uint64_t stream,
                                                   std::size_t samples, std::size_t steps, std::vector<double> dts,
                                                   std::size_t block = 4096) {
  const std::size_t width = input.state_size();
  std::vector<double> state(samples * width, 0.0);
  std::vector<std::vector<double>> values(steps, std::vector<double>(samples));
  for (std::size_t k = 0; k < steps; ++k) {
    for (std::size_t first = 0; first < samples; first += block) {
      RandomRequest request;
      request.seed = seed;
      request.stream = stream;
      request.first_sample = first;
      request.sample_count = std::min(block, samples - first);
      request.step = k;
      request.dt = dts[std::min(k, dts.size() - 1)];
      request.state = width > 0 ? state.data() + first * width : nullptr;
      request.values = values[k].data() + first;
      const Status status = input.draw(request);
      if (!status) throw std::runtime_error("draw failed: " + status.message());
    }
  }
  return values;
}

/// One step of `samples` values (a random variable, or a process at step 0).
inline std::vector<double> draw_values(const RandomInput& input, std::size_t samples, double dt = 1.0,
                                       std::uint64_t step = 0, std::uint64_t seed = 20240611,
                                       std::uint64_t stream = 7) {
  std::vector<double> values(samples);
  std::vector<double> state(samples * input.state_size(), 0.0);
  RandomRequest request{seed, stream, 0, samples, step, dt, state.empty() ? nullptr : state.data(), values.data()};
  const Status status = input.draw(request);
  if (!status) throw std::runtime_error("draw failed: " + status.message());
  return values;
}

struct SampleStatistics {
  std::size_t n = 0;
  double mean = 0.0;
  double variance = 0.0;        // unbiased
  double fourth_central = 0.0;  // sample central fourth moment

  /// Standard error of the sample mean, from the exact variance when given.
  [[nodiscard]] double mean_error(std::optional<double> exact_variance = {}) const {
    return std::sqrt(exact_variance.value_or(variance) / static_cast<double>(n));
  }
  /// Standard error of the sample variance: sqrt((mu4 - sigma^4) / n).
  [[nodiscard]] double variance_error() const {
    return std::sqrt(std::max(0.0, fourth_central - variance * variance) / static_cast<double>(n));
  }
};

inline SampleStatistics statistics(const std::vector<double>& x) {
  SampleStatistics s;
  s.n = x.size();
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double m2 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double d = (v - s.mean) * (v - s.mean);
    m2 += d;
    m4 += d * d;
  }
  s.variance = m2 / static_cast<double>(s.n - 1);
  s.fourth_central = m4 / static_cast<double>(s.n);
  return s;
}

/// Pearson correlation of paired samples.
inline double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const SampleStatistics sx = statistics(x), sy = statistics(y);
  double c = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) c += (x[i] - sx.mean) * (y[i] - sy.mean);
  return c / static_cast<double>(x.size() - 1) / std::sqrt(sx.variance * sy.variance);
}

/// One-sample Kolmogorov-Smirnov statistic sup |F_n - F|.
inline double ks_statistic(std::vector<double> x, const std::function<double(double)>& cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, (static_cast<double>(i) + 1.0) / n - f, f - static_cast<double>(i) / n});
  }
  return d;
}

/// Critical KS value at alpha = 1e-3: sqrt(-log(alpha / 2) / 2) / sqrt(n) = 1.95 / sqrt(n).
inline double ks_critical(std::size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

/// Standard normal CDF written independently of the plugins' own.
inline double phi_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// The schema a built plugin exports (copied, so it outlives the library).
inline Schema schema_of(const std::string& name) {
  boost::dll::shared_library library(plugin_directory() + "/" + name + ".drillsim.so",
                                     boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  const PluginDescription* description =
      library.get_alias<const PluginDescription*() noexcept>("drillsim_plugin_describe")();
  if (description == nullptr) throw std::runtime_error(name + ": describe() failed");
  return Schema(description->parameters);
}

/// What a config validator would say about `key = value` from the schema's declared range alone (written
/// here, independently of the host and of the plugins, so the test checks the declaration itself). Empty
/// when the value is allowed.
inline std::string schema_violation(const Schema& schema, const std::string& key, double value) {
  for (const ParamSpec& spec : schema) {
    if (spec.name != key) continue;
    bool ok = true;
    if (spec.minimum) ok = ok && (spec.minimum_exclusive ? value > *spec.minimum : value >= *spec.minimum);
    if (spec.maximum) ok = ok && (spec.maximum_exclusive ? value < *spec.maximum : value <= *spec.maximum);
    if (ok) return {};
    std::ostringstream out;
    out << "'" << key << "' = " << value << " breaks " << spec.rule();
    return out.str();
  }
  return "unknown key '" + key + "'";
}

}  // namespace drillsim::test::random
