// `drillsim plugins`: every loaded plugin with its schema, as text for people and JSON for tools.
#pragma once

#include <optional>
#include <string>

#include "plugin_registry.hpp"

namespace drillsim::host {

/// Text listing; with `name`, the full documentation of that plugin only. Throws PluginError for an
/// unknown name or kind (with the nearest valid one).
std::string plugin_catalogue_text(const PluginRegistry& registry, const std::string& name,
                                  const std::optional<PluginKind>& kind);
std::string plugin_catalogue_json(const PluginRegistry& registry, const std::string& name,
                                  const std::optional<PluginKind>& kind);

/// Parses a kind name ("friction_law", also "friction"), or throws PluginError listing the kinds.
PluginKind parse_kind(const std::string& text);

}  // namespace drillsim::host
