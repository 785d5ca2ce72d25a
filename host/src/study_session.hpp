// The steps between a study's config and its run that the command line (main.cpp) and the Python module share:
// the plugin registry a config sees, the --set overrides, and the validated plan, for a config read from a file
// or held in memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plugin_registry.hpp"
#include "study_config.hpp"

namespace drillsim::host {

/// Where a study's config comes from. A config in memory (Python's Study.from_toml(text), from_dict) still has a
/// `file`: its error messages name it and its relative paths ([plugins] paths, file parameters) start from its
/// folder. An empty `file` with no text (`drillsim plugins` without --config) means the working folder.
struct StudySource {
  std::filesystem::path file;
  std::optional<std::string> text = {};
};

/// The built-in folder, the config's [plugins] paths and DRILLSIM_PLUGIN_PATH, loaded in that order.
PluginRegistry load_registry(const StudySource& source, const std::filesystem::path& builtin_directory);
PluginRegistry load_registry(const StudySource& source);

/// Parses `table.key=value` arguments with the --set rules. [plugins] paths are refused: the plugins are loaded
/// before the overrides are read, so such an override would misstate the run in config.resolved.toml.
std::vector<Override> parse_overrides(const std::vector<std::string>& arguments);

/// load_study on the source (its text when held in memory).
StudyPlan load_plan(const StudySource& source, const PluginRegistry& registry, const std::vector<Override>& overrides,
                    std::optional<std::uint64_t> seed_override, const std::vector<std::string>& only_cases);

}  // namespace drillsim::host
