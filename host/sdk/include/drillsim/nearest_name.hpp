// "Did you mean ...?" suggestions for misspelt keys, tables, plugin names and quantities: one rule for the host
// and every plugin, so their messages read alike.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace drillsim {

/// Levenshtein distance, ignoring ASCII case.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `name`, or "" when none is within a third of the longer name (at least 2 edits):
/// a farther suggestion misleads more than it helps.
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)", or "" when no candidate is close.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace drillsim
