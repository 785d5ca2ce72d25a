// Plugin kind: solver. A solver drives one study: it reads its components (the config tables named by
// its slots), runs Monte Carlo / path integration / statistical linearisation, and writes results.
//
// The host owns all parallelism: `map_samples` spreads blocks of samples over threads (and MPI ranks)
// and returns the per-sample outputs in sample order, so any reduction a solver does over them is
// independent of thread count and chunking.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "drillsim/plugin.hpp"
#include "drillsim/results.hpp"

namespace drillsim {

/// Computes `count` consecutive samples starting at global index `first_sample`, writing
/// values_per_sample doubles per sample (sample-major) to `out`. Called concurrently for disjoint blocks.
using SampleKernel = std::function<Status(std::uint64_t first_sample, std::size_t count, double* out)>;

class StudyContext {
 public:
  StudyContext() = default;
  StudyContext(const StudyContext&) = delete;
  StudyContext& operator=(const StudyContext&) = delete;
  virtual ~StudyContext();

  /// The solver's own validated table.
  [[nodiscard]] virtual const ParameterSet& parameters() const noexcept = 0;

  /// The plugin wired to a single slot, or nullptr if the slot is optional and the config omits it.
  [[nodiscard]] virtual Plugin* component(const std::string& role) const noexcept = 0;
  /// The plugins of a `multiple` slot, with their sub-table names, in config order.
  [[nodiscard]] virtual std::vector<std::pair<std::string, Plugin*>> components(const std::string& role) const = 0;
  /// Random-stream id of a component ("excitation", "random.friction"), stable across runs and configs.
  [[nodiscard]] virtual std::uint64_t stream(const std::string& role) const noexcept = 0;

  template <class Interface>
  [[nodiscard]] Interface* get(const std::string& role) const noexcept {
    return dynamic_cast<Interface*>(component(role));
  }

  [[nodiscard]] virtual std::uint64_t seed() const noexcept = 0;
  [[nodiscard]] virtual std::size_t threads() const noexcept = 0;
  /// Name of the case being run ("base" when the config has no [cases]).
  [[nodiscard]] virtual const std::string& case_name() const noexcept = 0;

  /// Runs `kernel` over samples [0, sample_count) in blocks; `out` is resized to
  /// sample_count * values_per_sample. Stops early with StatusCode::cancelled on Ctrl-C.
  virtual Status map_samples(std::uint64_t sample_count, std::size_t values_per_sample, const SampleKernel& kernel,
                             std::vector<double>& out) = 0;
  /// Runs body(begin, end) over [0, count) on the thread pool (for non-sample work such as a PI grid).
  virtual void parallel_for(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) = 0;

  [[nodiscard]] virtual ResultSink& results() noexcept = 0;
  /// Progress of the current stage in [0, 1]; shown as a bar with ETA on a terminal.
  virtual void progress(const std::string& stage, double fraction) noexcept = 0;
  [[nodiscard]] virtual bool stop_requested() const noexcept = 0;
  virtual void warn(const std::string& message) = 0;
};

class Solver : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::solver;
  ~Solver() override;

  virtual Status run(StudyContext& context) noexcept = 0;
};

}  // namespace drillsim
