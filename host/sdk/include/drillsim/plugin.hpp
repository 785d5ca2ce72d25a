// Base of every plugin, the info record each library exports, and the export macro.
//
// A plugin library exports three symbols through BOOST_DLL_ALIAS:
//   drillsim_plugin_info     const PluginInfo* () noexcept   -- plain data, checked first
//   drillsim_plugin_describe const PluginDescription* () noexcept
//   drillsim_plugin_create   Plugin* (const ParameterSet&, Status&) noexcept
// The info record is plain C data so the host can read it safely before it trusts anything else.
#pragma once

#include <boost/dll/alias.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "drillsim/abi.hpp"
#include "drillsim/parameters.hpp"
#include "drillsim/status.hpp"

namespace drillsim {

enum class PluginKind : std::uint32_t {
  element_model = 1,
  bit_rock_law,
  friction_law,
  random_input,
  solver,
  post_processor,
  drag_model,
};

inline constexpr PluginKind all_plugin_kinds[] = {
    PluginKind::element_model, PluginKind::bit_rock_law,   PluginKind::friction_law, PluginKind::random_input,
    PluginKind::solver,        PluginKind::post_processor, PluginKind::drag_model};

/// "element_model", "bit_rock_law", "friction_law", "random_input", "solver", "post_processor", "drag_model".
const char* to_string(PluginKind kind) noexcept;

struct PluginInfo {
  std::uint32_t abi_version;
  std::uint32_t info_size;  // sizeof(PluginInfo) as the plugin saw it
  PluginKind kind;
  const char* name;
  const char* version;
  const char* summary;  // one line
  // Build fingerprint: all must equal the host's.
  const char* compiler;
  int glibcxx_cxx11_abi;
  int eigen_max_align_bytes;
};

/// A component a solver needs, wired by the config table of the same name, e.g. [model] or [friction].
/// With `multiple`, the table holds named sub-tables ([random.friction], [random.contact], ...).
struct Slot {
  std::string role;
  PluginKind kind;
  bool required = true;
  bool multiple = false;
  std::string doc;
};

struct PluginDescription {
  Schema parameters;
  std::vector<Slot> slots;  // solvers only
};

class Plugin {
 public:
  Plugin() = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  virtual ~Plugin();  // out of line, in the SDK library
};

namespace detail {
template <class T, class = void>
struct slots_of {
  static std::vector<Slot> get() { return {}; }
};
template <class T>
struct slots_of<T, std::void_t<decltype(T::slots())>> {
  static std::vector<Slot> get() { return T::slots(); }
};

/// Runs a constructor, turning any exception into a Status so none crosses the boundary.
template <class T>
Plugin* create_guarded(const ParameterSet& parameters, Status& status) noexcept {
  try {
    status = Status::ok();
    return new T(parameters);
  } catch (const std::exception& error) {
    status = Status::invalid(error.what());
  } catch (...) {
    status = Status::failure("unknown exception in plugin constructor");
  }
  return nullptr;
}
}  // namespace detail

}  // namespace drillsim

/// Exports `Class` (derived from one plugin kind's interface, with a static `schema()`, optionally a static
/// `slots()`, and a constructor taking `const drillsim::ParameterSet&`) as plugin `name`.
/// Use once per library, at namespace scope.
#define DRILLSIM_EXPORT_PLUGIN(Class, plugin_name, plugin_version, plugin_summary)                              \
  namespace drillsim_export {                                                                                   \
  const ::drillsim::PluginInfo* info() noexcept {                                                               \
    static const ::drillsim::PluginInfo record{::drillsim::abi_version,                                         \
                                               sizeof(::drillsim::PluginInfo),                                  \
                                               Class::kind,                                                     \
                                               plugin_name,                                                     \
                                               plugin_version,                                                  \
                                               plugin_summary,                                                  \
                                               DRILLSIM_COMPILER_ID,                                            \
                                               ::drillsim::glibcxx_cxx11_abi,                                   \
                                               ::drillsim::eigen_max_align_bytes};                              \
    return &record;                                                                                             \
  }                                                                                                             \
  const ::drillsim::PluginDescription* describe() noexcept {                                                    \
    try {                                                                                                       \
      static const ::drillsim::PluginDescription description{Class::schema(),                                   \
                                                             ::drillsim::detail::slots_of<Class>::get()};       \
      return &description;                                                                                      \
    } catch (...) {                                                                                             \
      return nullptr;                                                                                           \
    }                                                                                                           \
  }                                                                                                             \
  ::drillsim::Plugin* create(const ::drillsim::ParameterSet& parameters, ::drillsim::Status& status) noexcept { \
    return ::drillsim::detail::create_guarded<Class>(parameters, status);                                       \
  }                                                                                                             \
  }                                                                                                             \
  BOOST_DLL_ALIAS(drillsim_export::info, drillsim_plugin_info)                                                  \
  BOOST_DLL_ALIAS(drillsim_export::describe, drillsim_plugin_describe)                                          \
  BOOST_DLL_ALIAS(drillsim_export::create, drillsim_plugin_create)
