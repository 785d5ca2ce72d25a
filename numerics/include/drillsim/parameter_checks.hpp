// Range checks a law's or model's constructor runs against its own schema.
//
// The host validates a config against the schema before anything is constructed; the constructor repeats the
// check so that a plugin built directly (unit tests, another host) still refuses, say, a stick tolerance of
// zero with the same message. Reading the rule from the schema keeps it written in one place.
#pragma once

#include <cmath>
#include <drillsim/parameters.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

namespace drillsim::law_checks {

/// Formats a number with 12 significant digits (0.3 prints as 0.3).
inline std::string number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

/// Throws std::invalid_argument naming the first real or integer parameter outside its schema range.
inline void enforce_ranges(const Schema& schema, const ParameterSet& parameters) {
  for (const ParamSpec& spec : schema) {
    if (!parameters.has(spec.name)) continue;
    double value = 0.0;
    if (spec.type == ParamType::real)
      value = parameters.real(spec.name);
    else if (spec.type == ParamType::integer)
      value = static_cast<double>(parameters.integer(spec.name));
    else
      continue;
    bool inside = std::isfinite(value);
    if (inside && spec.minimum) inside = spec.minimum_exclusive ? value > *spec.minimum : value >= *spec.minimum;
    if (inside && spec.maximum) inside = spec.maximum_exclusive ? value < *spec.maximum : value <= *spec.maximum;
    if (inside) continue;
    const std::string rule = spec.rule();
    throw std::invalid_argument("parameter '" + spec.name + "' = " + number(value) +
                                " is out of range (rule: " + (rule.empty() ? std::string("finite") : rule) + ")");
  }
}

}  // namespace drillsim::law_checks
