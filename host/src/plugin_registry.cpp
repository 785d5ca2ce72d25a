#include "plugin_registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdlib>
#include <sstream>

#include "nearest_name.hpp"

namespace drillsim::host {

namespace fs = std::filesystem;

namespace {

bool valid_kind(PluginKind kind) {
  for (PluginKind k : all_plugin_kinds)
    if (k == kind) return true;
  return false;
}

std::string as_text(const char* s) { return s == nullptr ? std::string("(null)") : std::string(s); }

}  // namespace

fs::path PluginRegistry::builtin_directory() {
  const fs::path executable = boost::dll::program_location().string();
  return (executable.parent_path() / DRILLSIM_PLUGIN_RELATIVE_DIR).lexically_normal();
}

std::vector<fs::path> PluginRegistry::search_path(const fs::path& config_dir,
                                                  const std::vector<std::string>& config_paths) {
  std::vector<fs::path> dirs{builtin_directory()};
  for (const auto& p : config_paths) {
    fs::path path(p);
    dirs.push_back(path.is_absolute() ? path : (config_dir / path).lexically_normal());
  }
  if (const char* env = std::getenv("DRILLSIM_PLUGIN_PATH")) {
    std::stringstream stream(env);
    std::string item;
    while (std::getline(stream, item, ':'))
      if (!item.empty()) dirs.emplace_back(item);
  }
  return dirs;
}

void PluginRegistry::load_directories(const std::vector<fs::path>& directories) {
  for (const auto& dir : directories) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw PluginError("plugin folder '" + dir.string() + "' does not exist or is not a folder");
    std::vector<fs::path> files;
    for (const auto& item : fs::directory_iterator(dir))
      if (item.is_regular_file() && item.path().extension() == ".so") files.push_back(item.path());
    std::sort(files.begin(), files.end());  // deterministic order, so duplicate errors are stable
    for (const auto& file : files) load_library(file);
  }
}

void PluginRegistry::load_library(const fs::path& file) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(file, ec);
  const std::string key = ec ? file.string() : canonical.string();
  if (opened_.count(key) != 0) return;  // the same folder listed twice: each library is loaded once

  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    library->load(file.string(), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& error) {
    // Boost's exception carries only an error code; dlopen's own message says what is wrong.
    std::string reason = error.what();
    if (void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      dlclose(handle);
    } else if (const char* message = dlerror()) {
      reason = message;
    }
    throw PluginError("cannot load plugin library '" + file.string() + "': " + reason);
  }
  if (!library->has("drillsim_plugin_info"))
    throw PluginError("'" + file.string() + "' is not a drillsim plugin: it exports no drillsim_plugin_info");

  const PluginInfo* info = library->get_alias<const PluginInfo*() noexcept>("drillsim_plugin_info")();
  if (info == nullptr) throw PluginError("'" + file.string() + "': drillsim_plugin_info returned null");
  auto mismatch = [&](const std::string& field, const std::string& expected, const std::string& found) {
    return PluginError("plugin '" + file.string() + "' was built incompatibly: " + field + " expected " + expected +
                       ", found " + found + " (rebuild it against this drillsim SDK)");
  };
  if (info->abi_version != abi_version)
    throw mismatch("abi_version", std::to_string(abi_version), std::to_string(info->abi_version));
  if (info->info_size != sizeof(PluginInfo))
    throw mismatch("info_size", std::to_string(sizeof(PluginInfo)), std::to_string(info->info_size));
  if (!valid_kind(info->kind))
    throw mismatch("kind", "one of the seven plugin kinds", std::to_string(static_cast<unsigned>(info->kind)));
  if (as_text(info->compiler) != DRILLSIM_COMPILER_ID)
    throw mismatch("compiler", std::string("'") + DRILLSIM_COMPILER_ID + "'", "'" + as_text(info->compiler) + "'");
  if (info->glibcxx_cxx11_abi != glibcxx_cxx11_abi)
    throw mismatch("_GLIBCXX_USE_CXX11_ABI", std::to_string(glibcxx_cxx11_abi),
                   std::to_string(info->glibcxx_cxx11_abi));
  if (info->eigen_max_align_bytes != eigen_max_align_bytes)
    throw mismatch("EIGEN_MAX_ALIGN_BYTES", std::to_string(eigen_max_align_bytes),
                   std::to_string(info->eigen_max_align_bytes));
  if (!library->has("drillsim_plugin_describe") || !library->has("drillsim_plugin_create"))
    throw PluginError("plugin '" + file.string() + "' lacks drillsim_plugin_describe or drillsim_plugin_create");

  PluginEntry entry;
  entry.kind = info->kind;
  entry.name = as_text(info->name);
  entry.version = as_text(info->version);
  entry.summary = as_text(info->summary);
  entry.path = file;
  entry.library = library;
  entry.description = library->get_alias<const PluginDescription*() noexcept>("drillsim_plugin_describe")();
  entry.create = &library->get_alias<Plugin*(const ParameterSet&, Status&) noexcept>("drillsim_plugin_create");
  if (entry.description == nullptr)
    throw PluginError("plugin '" + file.string() + "': its schema could not be built (describe() failed)");

  const auto id = std::make_pair(entry.kind, entry.name);
  if (auto existing = entries_.find(id); existing != entries_.end())
    throw PluginError("two " + std::string(to_string(entry.kind)) + " plugins are named '" + entry.name + "': '" +
                      existing->second.path.string() + "' and '" + file.string() +
                      "' (remove one from the plugin path)");
  opened_[key] = library;
  entries_.emplace(id, std::move(entry));
}

const PluginEntry& PluginRegistry::find(PluginKind kind, const std::string& name) const {
  if (auto it = entries_.find({kind, name}); it != entries_.end()) return it->second;
  const auto valid = names(kind);
  std::string message = "unknown " + std::string(to_string(kind)) + " plugin '" + name + "'" +
                        did_you_mean(name, valid) + "; valid names: " + sorted_list(valid);
  if (const PluginEntry* other = find_any_kind(name))
    message += "; note: '" + name + "' is a " + to_string(other->kind) + " plugin";
  throw PluginError(message);
}

const PluginEntry* PluginRegistry::find_any_kind(const std::string& name) const {
  for (const auto& [id, entry] : entries_)
    if (id.second == name) return &entry;
  return nullptr;
}

std::vector<std::string> PluginRegistry::names(PluginKind kind) const {
  std::vector<std::string> out;
  for (const auto& [id, entry] : entries_)
    if (id.first == kind) out.push_back(id.second);
  return out;
}

std::vector<const PluginEntry*> PluginRegistry::entries() const {
  std::vector<const PluginEntry*> out;
  for (const auto& [id, entry] : entries_) out.push_back(&entry);
  return out;
}

std::shared_ptr<Plugin> PluginRegistry::create(const PluginEntry& entry, const ParameterSet& parameters) const {
  Status status;
  Plugin* raw = entry.create(parameters, status);
  if (raw == nullptr)
    throw PluginError(std::string(to_string(entry.kind)) + " '" + entry.name +
                      "': " + (status.message().empty() ? "construction failed" : status.message()));
  auto library = entry.library;
  return std::shared_ptr<Plugin>(raw, [library](Plugin* p) { delete p; });
}

}  // namespace drillsim::host
