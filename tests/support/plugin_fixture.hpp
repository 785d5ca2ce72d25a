// Loads one built plugin directly (bypassing config validation) for unit tests of a single plugin.
// Parameters not given take their schema defaults.
#pragma once

#include <boost/dll/shared_library.hpp>
#include <drillsim/sdk.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace drillsim::test {

/// Folder of the built-in plugins in the build tree (set by tests/CMakeLists.txt).
inline std::string plugin_directory() { return DRILLSIM_TEST_PLUGIN_DIR; }

template <class Interface>
std::shared_ptr<Interface> make_plugin(const std::string& name, const std::map<std::string, Value>& given = {}) {
  auto library =
      std::make_shared<boost::dll::shared_library>(plugin_directory() + "/" + name + ".drillsim.so",
                                                   boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  const PluginDescription* description =
      library->get_alias<const PluginDescription*() noexcept>("drillsim_plugin_describe")();
  if (description == nullptr) throw std::runtime_error(name + ": describe() failed");
  ParameterSet parameters;
  for (const ParamSpec& spec : description->parameters) {
    auto it = given.find(spec.name);
    if (it != given.end())
      parameters.set(spec.name, it->second);
    else if (!spec.required)
      parameters.set(spec.name, spec.default_value);
    else
      throw std::runtime_error(name + ": test did not give required parameter '" + spec.name + "'");
  }
  for (const auto& [key, value] : given) {
    bool known = false;
    for (const ParamSpec& spec : description->parameters) known = known || spec.name == key;
    if (!known) throw std::runtime_error(name + ": test gave unknown parameter '" + key + "'");
  }
  Status status;
  Plugin* raw =
      library->get_alias<Plugin*(const ParameterSet&, Status&) noexcept>("drillsim_plugin_create")(parameters, status);
  if (raw == nullptr) throw std::runtime_error(name + ": " + status.message());
  auto* typed = dynamic_cast<Interface*>(raw);
  if (typed == nullptr) {
    delete raw;
    throw std::runtime_error(name + ": not of the requested kind");
  }
  // The deleter co-owns the library, so the plugin's code outlives the object.
  return std::shared_ptr<Interface>(typed, [library](Interface* p) { delete p; });
}

}  // namespace drillsim::test
