// Plugin kind: random input (white noise, random variables, coloured processes, fields along MD).
#pragma once

#include <cstddef>
#include <cstdint>

#include "drillsim/plugin.hpp"

namespace drillsim {

/// One block of samples at one step. Values are keyed by (seed, stream, sample, step): samples are always
/// independent. Memoryless inputs (state_size() == 0: random variables, white noise) give independent values
/// at different steps, so a caller wanting one value per sample uses step 0, and one wanting a value per
/// element passes the element index. Coloured processes carry state, so their steps must be drawn in order
/// 0, 1, 2, ... for each sample.
struct RandomRequest {
  std::uint64_t seed = 0;
  std::uint64_t stream = 0;
  std::uint64_t first_sample = 0;  // global index of values[0]
  std::size_t sample_count = 0;
  std::uint64_t step = 0;    // time-step index; for a field along measured depth, the element index
  double dt = 0.0;           // time step in s; for a field along measured depth, the element length in m
  double* state = nullptr;   // state_size() doubles per sample, sample-major, zeroed by the caller before step 0
  double* values = nullptr;  // sample_count outputs
};

class RandomInput : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::random_input;
  ~RandomInput() override;

  /// True for a process in time or along measured depth (white noise, Ornstein-Uhlenbeck, Kanai-Tajimi),
  /// false for a random variable (its values do not depend on dt).
  [[nodiscard]] virtual bool is_process() const noexcept = 0;
  /// Doubles of state per sample a process carries between steps (0 if memoryless).
  [[nodiscard]] virtual std::size_t state_size() const noexcept { return 0; }
  /// Unit of the values, SI ("1" if dimensionless).
  [[nodiscard]] virtual const char* unit() const noexcept = 0;
  /// Exact mean and variance of one value (for a process: the stationary marginal at this dt).
  [[nodiscard]] virtual double mean(double dt) const noexcept = 0;
  [[nodiscard]] virtual double variance(double dt) const noexcept = 0;

  virtual Status draw(const RandomRequest& request) const noexcept = 0;
};

}  // namespace drillsim
