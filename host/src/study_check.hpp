// `drillsim check` is `drillsim run` without the computing: every component of every case and sweep point is
// constructed (survey files and other `file` parameters read), and each solver's validate() states every rule
// its run would otherwise find later. `run` does the same before its first case, so a config either runs or is
// refused up front (exit 2), every problem at its file:line:column.
#pragma once

#include <string>
#include <vector>

#include "plugin_registry.hpp"
#include "study_config.hpp"

namespace drillsim::host {

/// Throws ConfigError listing every problem of every case and point; returns the warnings (a method used
/// outside its validity), each prefixed with its case and location.
std::vector<std::string> check_plan(const StudyPlan& plan, const PluginRegistry& registry);

}  // namespace drillsim::host
