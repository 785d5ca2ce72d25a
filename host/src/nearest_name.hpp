// "Did you mean ...?" suggestions for misspelled keys, tables and plugin names.
#pragma once

#include <string>
#include <vector>

namespace drillsim::host {

std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `name` (Levenshtein), or "" if none is reasonably close.
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" or "".
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

/// "a, b, c" sorted.
std::string sorted_list(std::vector<std::string> names);

}  // namespace drillsim::host
