// The host's name hints: the SDK's suggestion rule (drillsim/nearest_name.hpp) and the sorted list of valid names
// that config and loader errors print.
#pragma once

#include <string>
#include <vector>

#include "drillsim/nearest_name.hpp"

namespace drillsim::host {

using drillsim::did_you_mean;
using drillsim::edit_distance;
using drillsim::nearest_name;

/// "a, b, c" sorted, duplicates removed; "(none)" when empty.
std::string sorted_list(std::vector<std::string> names);

}  // namespace drillsim::host
