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

/// Where `drillsim check` (and `run`, before it computes anything) collects the rules a study breaks. Each
/// problem names a config table ("" for the solver's own [solver] table, else e.g. "model" or
/// "random.kinetic_friction") and a key in it ("" for the table as a whole); the host reports it at that
/// key's file:line:column, or at the --set argument that gave the value.
class ConfigReport {
 public:
  ConfigReport() = default;
  ConfigReport(const ConfigReport&) = delete;
  ConfigReport& operator=(const ConfigReport&) = delete;
  virtual ~ConfigReport();

  virtual void error_at(const std::string& table, const std::string& key, const std::string& message) = 0;
  /// A method used outside its validity (shown on stderr and in run.json; an error under --strict).
  virtual void warning_at(const std::string& table, const std::string& key, const std::string& message) = 0;

  /// A rule broken by a key of the solver's own table.
  void error(const std::string& key, const std::string& message) { error_at("", key, message); }
  void warning(const std::string& key, const std::string& message) { warning_at("", key, message); }
  /// A failed Status from set-up code: at its key() in `table` when it names one, else at the table.
  void failed(const std::string& table, const Status& status) { error_at(table, status.key(), status.message()); }
};

/// The same checks inside run(): the first error becomes `status()` (its table and key in the message). A solver
/// writes its rules once, in a function taking a ConfigReport, and calls it from both validate() and run(). The host
/// has reported validate()'s warnings already, so run() drops them unless `forward_warnings` (for callers that run
/// a solver without validating it first).
class RunReport final : public ConfigReport {
 public:
  explicit RunReport(StudyContext& context, bool forward_warnings = false)
      : context_(context), forward_(forward_warnings) {}
  void error_at(const std::string& table, const std::string& key, const std::string& message) override {
    if (!status_) return;
    const std::string where = (table.empty() ? "[solver]" : "[" + table + "]") + (key.empty() ? "" : " " + key);
    status_ = table.empty() && !key.empty() ? Status::invalid_key(key, where + ": " + message)
                                            : Status::invalid(where + ": " + message);
  }
  void warning_at(const std::string& table, const std::string& key, const std::string& message) override {
    if (!forward_) return;
    const std::string where = (table.empty() ? "[solver]" : "[" + table + "]") + (key.empty() ? "" : " " + key);
    context_.warn(where + ": " + message);
  }
  [[nodiscard]] const Status& status() const noexcept { return status_; }

 private:
  StudyContext& context_;
  bool forward_;
  Status status_;
};

/// Bytes of memory this process may still allocate (MemAvailable of /proc/meminfo, or the cgroup limit if
/// lower); 0 if unknown. Solvers compare their estimate with it in validate().
[[nodiscard]] std::uint64_t available_memory_bytes() noexcept;
/// Reports an error at `key` when `bytes` (a solver's estimate for `what`) exceeds the available memory,
/// e.g. "needs 41.2 GiB for 2e+07 samples x 270 values, 23.1 GiB available".
void require_memory(ConfigReport& report, const std::string& key, double bytes, const std::string& what);

class Solver : public Plugin {
 public:
  static constexpr PluginKind kind = PluginKind::solver;
  ~Solver() override;

  /// Every rule the run would find later, checked without computing: stability limits, whole numbers of steps,
  /// grid sizes, required DOFs and roles, memory. The context's components are constructed; map_samples and
  /// parallel_for are not available here. `drillsim check` calls it for every case and sweep point, and `run`
  /// calls it before any case starts, so a config either runs or is refused up front (exit 2). The default
  /// accepts everything; a solver overrides it with the set-up its run() does before the first sample.
  virtual Status validate(StudyContext& context, ConfigReport& report) noexcept;

  virtual Status run(StudyContext& context) noexcept = 0;
};

}  // namespace drillsim
