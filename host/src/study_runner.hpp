// Runs a validated StudyPlan: builds the components of each (case, sweep point), runs the solver, the
// analysis post-processors and the writers, and publishes the results folder atomically.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "drillsim/results.hpp"
#include "mpi_layer.hpp"
#include "plugin_registry.hpp"
#include "results_folder.hpp"
#include "study_check.hpp"
#include "study_config.hpp"

namespace drillsim::host {

struct RunOptions {
  std::filesystem::path output;  // empty: default_output_directory (results/<study>-<UTC time>-<suffix>)
  std::size_t threads = 0;       // 0: all cores
  bool quiet = false;
  bool force = false;
  bool strict = false;                           // every warning stops the run (exit 3) before it publishes
  std::vector<std::string> validation_warnings;  // from check_plan, reported with the run's own
  std::size_t sample_block = 64;                 // samples per map_samples block; never changes results
  std::string command_line;
  const std::atomic<bool>* stop = nullptr;        // set by the SIGINT / SIGTERM handler
  const std::atomic<int>* stop_signal = nullptr;  // which signal it was (SIGINT, SIGTERM), to say so; may be null
  const MpiLayer* mpi = nullptr;                  // null: a single process
  std::vector<std::pair<std::string, double>> prior_stages;  // wall time (s) of loading and validating
  std::uint64_t checkpoint_every = 0;  // samples per rank between checkpoint writes; 0: no checkpoints
  bool resume = false;                 // continue the checkpointed run in the output's temporary folder
  std::vector<std::string> overrides;  // the --set arguments, recorded for --resume
  std::vector<std::string> cases;      // the --case arguments, recorded for --resume
  std::optional<std::uint64_t> seed_override;
  // false: a run in memory (the Python module's): no folder is made and no writer runs; the results come back in
  // RunOutcome::store and RunOutcome::summary_json alone. Checkpoints need a folder, so they are refused then.
  bool publish = true;
  // Called with every progress update the bar receives (from worker threads, whether or not the bar draws).
  std::function<void(const std::string& label, double fraction)> on_progress = {};
  // check_plan's solver objects, each run in place of a new one (taken as its point runs); null: new objects.
  ValidatedSolvers* validated = nullptr;
};

/// A run that started but failed (exit code 3); the message says why.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOutcome {
  std::filesystem::path directory;  // empty for a run in memory (RunOptions::publish false)
  std::vector<std::string> files;
  std::vector<std::string> warnings;
  ResultStore store;         // every table, array and plot the writers were given
  std::string summary_json;  // summary.json's text
};

/// A failed run removes its temporary folder, unless it holds a checkpoint to resume (the message says so).
RunOutcome run_study(const StudyPlan& plan, const PluginRegistry& registry, const RunOptions& options);

}  // namespace drillsim::host
