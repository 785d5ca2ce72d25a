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
#include <stdexcept>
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
  controller,  // added after ABI 4's kinds: the existing values keep their numbers, so no plugin is rebuilt
};

inline constexpr PluginKind all_plugin_kinds[] = {
    PluginKind::element_model, PluginKind::bit_rock_law,   PluginKind::friction_law, PluginKind::random_input,
    PluginKind::solver,        PluginKind::post_processor, PluginKind::drag_model,   PluginKind::controller};

/// "element_model", "bit_rock_law", "friction_law", "random_input", "solver", "post_processor", "drag_model",
/// "controller".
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

/// What a random-input slot takes (docs/config.md, "random variables and processes"): a random *variable*
/// (gaussian, uniform, lognormal, bernoulli) is drawn once per sample, or once per element or node where the
/// role is a field; a random *process* (white noise, Ornstein-Uhlenbeck, Kanai-Tajimi) evolves with time (or
/// along measured depth). The host refuses the wrong one at `check`, naming the role and the alternatives.
enum class RandomNature : std::uint32_t { any = 0, variable, process };

/// One named sub-table of a `multiple` slot, e.g. [random.kinetic_friction].
struct SlotMember {
  std::string name;
  RandomNature nature = RandomNature::any;  // for random-input slots
  bool required = false;
  std::string doc;
};

/// A component a solver needs, wired by the config table of the same name, e.g. [model] or [friction].
/// With `multiple`, the table holds named sub-tables ([random.friction], [random.contact], ...); `members`
/// lists the names the solver reads, so a misspelt one is a config error (empty: any name is accepted).
struct Slot {
  std::string role;
  PluginKind kind;
  bool required = true;
  bool multiple = false;
  std::string doc;
  RandomNature nature = RandomNature::any;  // for a single random-input slot
  std::vector<SlotMember> members = {};
};

/// Thrown by a plugin constructor for a rule broken by one of its parameters (two parameters that disagree,
/// a value the schema's range cannot express): the host reports it at that key's file:line:column. Any other
/// std::exception is reported at the plugin's table.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string key, const std::string& message) : std::invalid_argument(message), key_(std::move(key)) {}
  [[nodiscard]] const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

struct PluginDescription {
  Schema parameters;
  std::vector<Slot> slots;                  // solvers only
  RandomNature nature = RandomNature::any;  // random inputs: variable or process (`static constexpr nature`)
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

template <class T, class = void>
struct nature_of {
  static constexpr RandomNature get() { return RandomNature::any; }
};
template <class T>
struct nature_of<T, std::void_t<decltype(T::nature)>> {
  static constexpr RandomNature get() { return T::nature; }
};

/// Runs a constructor, turning any exception into a Status so none crosses the boundary.
template <class T>
Plugin* create_guarded(const ParameterSet& parameters, Status& status) noexcept {
  try {
    status = Status::ok();
    return new T(parameters);
  } catch (const ParameterError& error) {
    status = Status::invalid_key(error.key(), error.what());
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
#define DRILLSIM_EXPORT_PLUGIN(Class, plugin_name, plugin_version, plugin_summary)                                   \
  namespace drillsim_export {                                                                                        \
  const ::drillsim::PluginInfo* info() noexcept {                                                                    \
    static const ::drillsim::PluginInfo record{::drillsim::abi_version,                                              \
                                               sizeof(::drillsim::PluginInfo),                                       \
                                               Class::kind,                                                          \
                                               plugin_name,                                                          \
                                               plugin_version,                                                       \
                                               plugin_summary,                                                       \
                                               DRILLSIM_COMPILER_ID,                                                 \
                                               ::drillsim::glibcxx_cxx11_abi,                                        \
                                               ::drillsim::eigen_max_align_bytes};                                   \
    return &record;                                                                                                  \
  }                                                                                                                  \
  const ::drillsim::PluginDescription* describe() noexcept {                                                         \
    try {                                                                                                            \
      static const ::drillsim::PluginDescription description{                                                        \
          Class::schema(), ::drillsim::detail::slots_of<Class>::get(), ::drillsim::detail::nature_of<Class>::get()}; \
      return &description;                                                                                           \
    } catch (...) {                                                                                                  \
      return nullptr;                                                                                                \
    }                                                                                                                \
  }                                                                                                                  \
  ::drillsim::Plugin* create(const ::drillsim::ParameterSet& parameters, ::drillsim::Status& status) noexcept {      \
    return ::drillsim::detail::create_guarded<Class>(parameters, status);                                            \
  }                                                                                                                  \
  }                                                                                                                  \
  BOOST_DLL_ALIAS(drillsim_export::info, drillsim_plugin_info)                                                       \
  BOOST_DLL_ALIAS(drillsim_export::describe, drillsim_plugin_describe)                                               \
  BOOST_DLL_ALIAS(drillsim_export::create, drillsim_plugin_create)
