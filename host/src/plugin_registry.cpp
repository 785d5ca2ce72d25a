#include "plugin_registry.hpp"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdint>
#include <cstdlib>
#include <cstring>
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

constexpr const char* plugin_suffix = ".drillsim.so";

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The loaded segments of one library, from its program headers: what it may point into.
class Segments {
 public:
  explicit Segments(void* handle) {
    link_map* map = nullptr;
    if (dlinfo(handle, RTLD_DI_LINKMAP, &map) != 0 || map == nullptr) return;
    map_ = map;
    dl_iterate_phdr(&Segments::collect, this);
  }
  /// [address, address + bytes) lies in one segment that is readable (and executable, if asked).
  [[nodiscard]] bool hold(const void* address, std::size_t bytes, bool executable) const noexcept {
    const auto a = reinterpret_cast<std::uintptr_t>(address);
    for (const auto& s : list_)
      if (a >= s.begin && a <= s.end && bytes <= s.end - a && (s.flags & PF_R) && (!executable || (s.flags & PF_X)))
        return true;
    return false;
  }
  /// A NUL-terminated string lies wholly in a readable segment.
  [[nodiscard]] bool hold_text(const char* text) const noexcept {
    const auto a = reinterpret_cast<std::uintptr_t>(text);
    for (const auto& s : list_)
      if (a >= s.begin && a < s.end && (s.flags & PF_R)) return std::memchr(text, 0, s.end - a) != nullptr;
    return false;
  }

 private:
  struct Segment {
    std::uintptr_t begin, end;
    ElfW(Word) flags;
  };
  static int collect(dl_phdr_info* info, std::size_t, void* data) {
    auto* self = static_cast<Segments*>(data);
    if (info->dlpi_addr != self->map_->l_addr || info->dlpi_name == nullptr || self->map_->l_name == nullptr ||
        std::strcmp(info->dlpi_name, self->map_->l_name) != 0)
      return 0;
    for (ElfW(Half) i = 0; i < info->dlpi_phnum; ++i) {
      const ElfW(Phdr)& h = info->dlpi_phdr[i];
      if (h.p_type == PT_LOAD)
        self->list_.push_back({info->dlpi_addr + h.p_vaddr, info->dlpi_addr + h.p_vaddr + h.p_memsz, h.p_flags});
    }
    return 1;
  }
  const link_map* map_ = nullptr;
  std::vector<Segment> list_;
};

/// Calls drillsim_plugin_info only once the ELF symbol has the shape DRILLSIM_EXPORT_PLUGIN gives it (a
/// pointer-sized object of the library itself, holding the address of code in the library), and returns the
/// record only if its first two fields (abi_version, info_size) lie in the library. A library whose symbol has
/// another shape (a function of that name, a plain variable) used to be called anyway and crash the host.
const PluginInfo* checked_info(const boost::dll::shared_library& library, const Segments& segments,
                               const fs::path& file) {
  const std::string name = "'" + file.string() + "': drillsim_plugin_info ";
  void* symbol = dlsym(library.native(), "drillsim_plugin_info");
  Dl_info where{};
  void* extra = nullptr;  // dladdr1 stores a pointer to the symbol's ELF entry here
  if (symbol == nullptr || dladdr1(symbol, &where, &extra, RTLD_DL_SYMENT) == 0 || extra == nullptr)
    throw PluginError(name + "cannot be inspected (no ELF symbol entry)");
  if (!segments.hold(symbol, sizeof(void*), false))
    throw PluginError(name + "is not defined in this library (it comes from a library it links)");
  const auto* entry = static_cast<const ElfW(Sym)*>(extra);
  const unsigned type = ELF64_ST_TYPE(entry->st_info);
  if (type == STT_FUNC || type == STT_GNU_IFUNC)
    throw PluginError(name +
                      "is a function; a plugin exports it as the pointer BOOST_DLL_ALIAS makes (build it with "
                      "DRILLSIM_EXPORT_PLUGIN): refused without calling it");
  if (type != STT_OBJECT || entry->st_size != sizeof(void*))
    throw PluginError(name + "has the wrong shape: expected a pointer (an object of " + std::to_string(sizeof(void*)) +
                      " bytes), found an ELF symbol of type " + std::to_string(type) + " and " +
                      std::to_string(entry->st_size) + " bytes (build the plugin with DRILLSIM_EXPORT_PLUGIN)");
  void* function = nullptr;
  std::memcpy(&function, symbol, sizeof function);
  if (!segments.hold(function, 1, true))
    throw PluginError(name + "does not point to code in the library: refused without calling it");
  const PluginInfo* info = reinterpret_cast<const PluginInfo* (*)() noexcept>(function)();
  if (info == nullptr) throw PluginError(name + "returned null");
  if (!segments.hold(info, 2 * sizeof(std::uint32_t), false))
    throw PluginError(name + "returned a record outside the library");
  return info;
}

}  // namespace

fs::path PluginRegistry::builtin_directory() {
  const fs::path executable = boost::dll::program_location().string();
  return (executable.parent_path() / DRILLSIM_PLUGIN_RELATIVE_DIR).lexically_normal();
}

std::vector<fs::path> PluginRegistry::search_path(const fs::path& config_dir,
                                                  const std::vector<std::string>& config_paths) {
  return search_path(builtin_directory(), config_dir, config_paths);
}

std::vector<fs::path> PluginRegistry::search_path(const fs::path& builtin, const fs::path& config_dir,
                                                  const std::vector<std::string>& config_paths) {
  std::vector<fs::path> dirs{builtin};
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

std::vector<fs::path> PluginRegistry::plugin_files(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw PluginError("plugin folder '" + dir.string() + "' does not exist or is not a folder");
  std::vector<fs::path> files;
  for (const auto& item : fs::directory_iterator(dir)) {
    if (!item.is_regular_file()) continue;
    const std::string name = item.path().filename().string();
    if (ends_with(name, plugin_suffix))
      files.push_back(item.path());
    else if (item.path().extension() == ".so")
      not_plugins_.push_back(item.path());  // not ours by name: never opened, so never run
  }
  std::sort(files.begin(), files.end());  // deterministic order, so duplicate errors are stable
  return files;
}

void PluginRegistry::load_directories(const std::vector<fs::path>& directories) {
  for (const auto& dir : directories)
    for (const auto& file : plugin_files(dir)) load_library(file);
}

void PluginRegistry::index_builtin_directory(const fs::path& directory) {
  for (const auto& file : plugin_files(directory)) {
    const std::string stem = file.filename().string();
    indexed_.emplace(stem.substr(0, stem.size() - std::strlen(plugin_suffix)), file);
  }
}

void PluginRegistry::open_indexed(const std::string& name) const {
  const auto it = indexed_.find(name);
  if (it == indexed_.end()) return;
  const fs::path file = it->second;
  indexed_.erase(it);  // before opening: a library that fails to open is reported once, not at every lookup
  open(file, true);
}

void PluginRegistry::open_all_indexed() const {
  while (!indexed_.empty()) open_indexed(indexed_.begin()->first);
}

void PluginRegistry::load_library(const fs::path& file) { open(file, false); }

void PluginRegistry::open(const fs::path& file, bool named_after_plugin) const {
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

  const Segments segments(library->native());
  const PluginInfo* info = checked_info(*library, segments, file);
  auto mismatch = [&](const std::string& field, const std::string& expected, const std::string& found) {
    return PluginError("plugin '" + file.string() + "' was built incompatibly: " + field + " expected " + expected +
                       ", found " + found + " (rebuild it against this drillsim SDK)");
  };
  if (info->abi_version < abi_version)
    throw PluginError("plugin '" + file.string() + "' was built for an older drillsim SDK (abi_version " +
                      std::to_string(info->abi_version) + ", this host has " + std::to_string(abi_version) +
                      ": the interfaces changed) and must be rebuilt against this SDK");
  if (info->abi_version != abi_version)
    throw mismatch("abi_version", std::to_string(abi_version), std::to_string(info->abi_version));
  if (info->info_size != sizeof(PluginInfo))
    throw mismatch("info_size", std::to_string(sizeof(PluginInfo)), std::to_string(info->info_size));
  if (!segments.hold(info, sizeof(PluginInfo), false))
    throw PluginError("'" + file.string() + "': its drillsim_plugin_info record does not lie in the library");
  for (const char* text : {info->name, info->version, info->summary, info->compiler})
    if (text != nullptr && !segments.hold_text(text))
      throw PluginError("'" + file.string() +
                        "': a text of its drillsim_plugin_info record does not lie in the library");
  if (!valid_kind(info->kind))
    throw mismatch("kind", "one of the eight plugin kinds", std::to_string(static_cast<unsigned>(info->kind)));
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
  if (named_after_plugin && file.filename().string() != entry.name + plugin_suffix)
    throw PluginError("built-in plugin library '" + file.string() + "' declares the name '" + entry.name +
                      "': a built-in plugin's file is named <name>" + plugin_suffix +
                      " (the host opens it by that name; rebuild drillsim)");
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
  open_indexed(name);
  if (auto it = entries_.find({kind, name}); it != entries_.end()) return it->second;
  const auto valid = names(kind);
  std::string message = "unknown " + std::string(to_string(kind)) + " plugin '" + name + "'" +
                        did_you_mean(name, valid) + "; valid names: " + sorted_list(valid);
  if (const PluginEntry* other = find_any_kind(name))
    message += "; note: '" + name + "' is a " + to_string(other->kind) + " plugin";
  if (!not_plugins_.empty()) {
    message += "; note: " + std::to_string(not_plugins_.size()) +
               " .so file(s) in the plugin folders were not opened, as a plugin's file is named <name>" +
               plugin_suffix + ": '" + not_plugins_.front().string() + "'" + (not_plugins_.size() > 1 ? ", ..." : "");
  }
  throw PluginError(message);
}

const PluginEntry* PluginRegistry::find_any_kind(const std::string& name) const {
  open_indexed(name);
  for (const auto& [id, entry] : entries_)
    if (id.second == name) return &entry;
  return nullptr;
}

std::vector<const PluginEntry*> PluginRegistry::entries_named(const std::string& name) const {
  open_indexed(name);
  std::vector<const PluginEntry*> out;
  for (const auto& [id, entry] : entries_)
    if (id.second == name) out.push_back(&entry);
  return out;
}

std::vector<std::string> PluginRegistry::names(PluginKind kind) const {
  open_all_indexed();
  std::vector<std::string> out;
  for (const auto& [id, entry] : entries_)
    if (id.first == kind) out.push_back(id.second);
  return out;
}

std::vector<const PluginEntry*> PluginRegistry::entries() const {
  open_all_indexed();
  std::vector<const PluginEntry*> out;
  for (const auto& [id, entry] : entries_) out.push_back(&entry);
  return out;
}

void PluginRegistry::add_in_process(PluginEntry entry) {
  if (!entry.make || !entry.owned_description || !valid_kind(entry.kind))
    throw PluginError("in-process plugin '" + entry.name + "': needs a kind, a factory and a description");
  open_all_indexed();  // a law defined in Python cannot shadow a built-in one, opened or not
  entry.description = entry.owned_description.get();
  const auto id = std::make_pair(entry.kind, entry.name);
  if (auto existing = entries_.find(id); existing != entries_.end())
    throw PluginError("a " + std::string(to_string(entry.kind)) + " plugin is already named '" + entry.name + "' ('" +
                      existing->second.path.string() + "'); give the in-process one another name");
  entries_.emplace(id, std::move(entry));
}

std::shared_ptr<Plugin> PluginRegistry::create(const PluginEntry& entry, const ParameterSet& parameters) const {
  Status status;
  Plugin* raw = entry.make ? entry.make(parameters, status) : entry.create(parameters, status);
  if (raw == nullptr)
    throw PluginError(std::string(to_string(entry.kind)) + " '" + entry.name +
                      "': " + (status.message().empty() ? "construction failed" : status.message()));
  auto library = entry.library;
  return std::shared_ptr<Plugin>(raw, [library](Plugin* p) { delete p; });
}

}  // namespace drillsim::host
