// Finds, checks and loads plugin libraries.
//
// Search order: the built-in folder next to the executable, `[plugins] paths` of the config (relative to
// the config file), then DRILLSIM_PLUGIN_PATH (colon-separated). Only files named *.drillsim.so are opened
// (a plugin folder may hold other libraries). The built-in folder can be indexed instead of loaded: its
// libraries are named after their plugins (<name>.drillsim.so, checked when one is opened), so a lookup by name
// opens only that file, and listing the names opens the rest. A run or check then opens the few plugins its
// config names, not all of them (under the sanitizers each library costs milliseconds of relocations at
// startup). Every other folder is loaded whole, because a third party's file may be named otherwise (its
// plugin's name is known only once it is open). Every library is opened once with RTLD_NOW | RTLD_LOCAL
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
  /// Lists the *.drillsim.so files of the built-in folder without opening them; a lookup of a name opens
  /// <name>.drillsim.so there (which must declare that name), a listing opens them all. Call it before
  /// load_directories for the other folders, so a duplicate name is found as when every folder is loaded.
  void index_builtin_directory(const std::filesystem::path& directory);
  /// Loads one library file; throws PluginError naming the file on any problem.
  void load_library(const std::filesystem::path& file);

  /// Registers an in-process plugin (`make` and `owned_description` set, no library); throws PluginError if a
  /// plugin of that kind already has its name (a law defined in Python cannot shadow a built-in one).
  void add_in_process(PluginEntry entry);

  /// Throws PluginError listing the valid names of that kind and the nearest one. The lookups and listings
  /// below open indexed built-in libraries on first use, so they are not safe to call from several threads at
  /// once (the host calls them while it reads a config; runs only call `create`).
  [[nodiscard]] const PluginEntry& find(PluginKind kind, const std::string& name) const;
  [[nodiscard]] const PluginEntry* find_any_kind(const std::string& name) const;
  /// Every plugin of that name, of any kind (a name may serve two kinds), in kind order.
  [[nodiscard]] std::vector<const PluginEntry*> entries_named(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> names(PluginKind kind) const;
  [[nodiscard]] std::vector<const PluginEntry*> entries() const;

  /// Builds an object from a validated parameter set; the object co-owns its library.
  [[nodiscard]] std::shared_ptr<Plugin> create(const PluginEntry& entry, const ParameterSet& parameters) const;

 private:
  std::vector<std::filesystem::path> plugin_files(const std::filesystem::path& directory);
  void open(const std::filesystem::path& file, bool named_after_plugin) const;
  void open_indexed(const std::string& name) const;  // the indexed built-in library of that name, if any
  void open_all_indexed() const;

  // Mutable: an indexed built-in library is opened by the first lookup that needs it (a cache of the folder's
  // contents, not state a caller can observe other than through the time a lookup takes).
  mutable std::map<std::pair<PluginKind, std::string>, PluginEntry> entries_;
  mutable std::map<std::string, std::shared_ptr<boost::dll::shared_library>> opened_;  // by canonical path
  mutable std::map<std::string, std::filesystem::path> indexed_;  // built-in files not yet opened, by plugin name
  std::vector<std::filesystem::path> not_plugins_;                // *.so files in the folders not named *.drillsim.so
};

}  // namespace drillsim::host
