// Finds, checks and loads plugin libraries.
//
// Search order: the built-in folder next to the executable, `[plugins] paths` of the config (relative to
// the config file), then DRILLSIM_PLUGIN_PATH (colon-separated). Only files named *.drillsim.so are opened
// (a plugin folder may hold other libraries). Every library is opened once with RTLD_NOW | RTLD_LOCAL
// (which runs its static initialisers: opening a library runs its code). Before drillsim_plugin_info is
// called, its ELF symbol must be the pointer BOOST_DLL_ALIAS exports, defined in the library and pointing to
// code in the library; the record it returns must lie in the library, and is checked (ABI version, size,
// kind, fingerprint) before any other symbol is touched. Objects made from a library co-own it, so its code
// outlives them.
#pragma once

#include <boost/dll/shared_library.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "drillsim/plugin.hpp"

namespace drillsim::host {

/// A plugin-loading failure; the message names the file.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PluginEntry {
  PluginKind kind;
  std::string name;
  std::string version;
  std::string summary;
  std::filesystem::path path;
  std::shared_ptr<boost::dll::shared_library> library;
  const PluginDescription* description = nullptr;
  Plugin* (*create)(const ParameterSet&, Status&) noexcept = nullptr;
  // An in-process plugin (a law written in Python and registered by the Python module) has no library: `make`
  // builds its objects and `owned_description` keeps its schema alive; `create` stays null.
  std::function<Plugin*(const ParameterSet&, Status&)> make = {};
  std::shared_ptr<const PluginDescription> owned_description = {};
};

class PluginRegistry {
 public:
  /// Folder of the built-in plugins, found relative to the running executable.
  static std::filesystem::path builtin_directory();

  /// The folders searched, in order, for a config at `config_dir` with `[plugins] paths`.
  static std::vector<std::filesystem::path> search_path(const std::filesystem::path& config_dir,
                                                        const std::vector<std::string>& config_paths);
  /// The same with another built-in folder (the Python module's, found relative to the module, not to python3).
  static std::vector<std::filesystem::path> search_path(const std::filesystem::path& builtin,
                                                        const std::filesystem::path& config_dir,
                                                        const std::vector<std::string>& config_paths);

  /// Loads every *.drillsim.so in the folders (a missing folder named by the user is an error); other *.so
  /// files are not opened, and are named if a plugin is then not found.
  void load_directories(const std::vector<std::filesystem::path>& directories);
  /// Loads one library file; throws PluginError naming the file on any problem.
  void load_library(const std::filesystem::path& file);

  /// Registers an in-process plugin (`make` and `owned_description` set, no library); throws PluginError if a
  /// plugin of that kind already has its name (a law defined in Python cannot shadow a built-in one).
  void add_in_process(PluginEntry entry);

  /// Throws PluginError listing the valid names of that kind and the nearest one.
  [[nodiscard]] const PluginEntry& find(PluginKind kind, const std::string& name) const;
  [[nodiscard]] const PluginEntry* find_any_kind(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> names(PluginKind kind) const;
  [[nodiscard]] std::vector<const PluginEntry*> entries() const;

  /// Builds an object from a validated parameter set; the object co-owns its library.
  [[nodiscard]] std::shared_ptr<Plugin> create(const PluginEntry& entry, const ParameterSet& parameters) const;

 private:
  std::map<std::pair<PluginKind, std::string>, PluginEntry> entries_;
  std::map<std::string, std::shared_ptr<boost::dll::shared_library>> opened_;  // by canonical path
  std::vector<std::filesystem::path> not_plugins_;  // *.so files in the folders not named *.drillsim.so
};

}  // namespace drillsim::host
