// `drillsim check` is `drillsim run` without the computing: every component of every case and sweep point is
// constructed (survey files and other `file` parameters read), and each solver's validate() states every rule
// its run would otherwise find later. `run` does the same before its first case, so a config either runs or is
// refused up front (exit 2), every problem at its file:line:column.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "plugin_registry.hpp"
#include "study_config.hpp"

namespace drillsim::host {

/// The solver objects check_plan validated, per case and sweep point of the plan ([case][point]), for `run` to run:
/// what a solver's validate() found (monte_carlo's leave_stick cycle) is not computed a second time. Only the solver
/// is kept; its run() gets components built anew from the same tables. One object per point stays alive until its
/// point runs (the runner takes it), so `check` keeps none. At most `limit` objects are kept, so that a sweep of up
/// to a million points does not hold a million solvers: the points past it build their solver anew (the same
/// results; their validate() work is done twice, as before).
struct ValidatedSolvers {
  static constexpr std::size_t limit = 1024;
  std::vector<std::vector<std::shared_ptr<Plugin>>> objects = {};

  /// The object of (case_index, point), taken out (null: none kept there).
  std::shared_ptr<Plugin> take(std::size_t case_index, std::size_t point) noexcept;
};

/// Throws ConfigError listing every problem of every case and point; returns the warnings (a method used
/// outside its validity), each prefixed with its case and location. With `keep`, the validated solver objects go
/// there.
std::vector<std::string> check_plan(const StudyPlan& plan, const PluginRegistry& registry,
                                    ValidatedSolvers* keep = nullptr);

}  // namespace drillsim::host
