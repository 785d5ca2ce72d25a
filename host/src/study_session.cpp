#include "study_session.hpp"

#include <stdexcept>

namespace drillsim::host {

namespace fs = std::filesystem;

PluginRegistry load_registry(const StudySource& source, const fs::path& builtin_directory) {
  std::vector<std::string> paths;
  fs::path dir = fs::current_path();
  if (!source.file.empty() || source.text) {
    paths = config_plugin_paths(source.file, source.text ? &*source.text : nullptr);
    dir = fs::absolute(source.file).parent_path();
  }
  PluginRegistry registry;
  // The built-in folder (first in the search path) is indexed, opened plugin by plugin as the config names them;
  // the others are loaded whole (plugin_registry.hpp says why).
  std::vector<fs::path> folders = PluginRegistry::search_path(builtin_directory, dir, paths);
  registry.index_builtin_directory(folders.front());
  folders.erase(folders.begin());
  registry.load_directories(folders);
  return registry;
}

PluginRegistry load_registry(const StudySource& source) {
  return load_registry(source, PluginRegistry::builtin_directory());
}

std::vector<Override> parse_overrides(const std::vector<std::string>& arguments) {
  std::vector<Override> overrides;
  for (const auto& argument : arguments) {
    Override o = parse_override(argument);
    if (o.path == "plugins" || o.path.rfind("plugins.", 0) == 0)
      throw std::invalid_argument("--set " + argument +
                                  ": [plugins] paths cannot be overridden (the plugins are loaded before the "
                                  "overrides are read); write it in the config, or use DRILLSIM_PLUGIN_PATH");
    overrides.push_back(std::move(o));
  }
  return overrides;
}

StudyPlan load_plan(const StudySource& source, const PluginRegistry& registry, const std::vector<Override>& overrides,
                    std::optional<std::uint64_t> seed_override, const std::vector<std::string>& only_cases) {
  return load_study(source.file, registry, overrides, seed_override, only_cases, source.text ? &*source.text : nullptr);
}

}  // namespace drillsim::host
