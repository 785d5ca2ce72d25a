// Range checks a random-input constructor runs against its own schema.
//
// The host validates a config against the schema before anything is constructed; a constructor repeats the
// check so that a caller who builds a plugin directly (unit tests, another host) still cannot run a model
// with, say, a negative standard deviation. Reading the rule from the schema keeps it written in one place.
#pragma once

#include <cmath>
#include <cstddef>
#include <drillsim/parameters.hpp>
#include <drillsim/random_input.hpp>
#include <drillsim/status.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

namespace drillsim::random_inputs {

/// Why `value` breaks the range of real parameter `spec` ("" when it does not). Non-finite values always do.
inline std::string range_violation(const ParamSpec& spec, double value) {
  bool inside = std::isfinite(value);
  if (inside && spec.minimum) inside = spec.minimum_exclusive ? value > *spec.minimum : value >= *spec.minimum;
  if (inside && spec.maximum) inside = spec.maximum_exclusive ? value < *spec.maximum : value <= *spec.maximum;
  if (inside) return {};
  std::ostringstream out;
  out.precision(17);
  out << "parameter '" << spec.name << "' = " << value << " is out of range";
  const std::string rule = spec.rule();
  out << (rule.empty() ? " (it must be finite)" : " (rule: " + rule + ")");
  return out.str();
}

/// Throws std::invalid_argument naming the first real parameter that breaks its schema range.
inline void enforce_ranges(const Schema& schema, const ParameterSet& parameters) {
  for (const ParamSpec& spec : schema) {
    if (spec.type != ParamType::real || !parameters.has(spec.name)) continue;
    const std::string message = range_violation(spec, parameters.real(spec.name));
    if (!message.empty()) throw std::invalid_argument(message);
  }
}

/// The checks every draw() shares: buffers present and, for a process, a positive finite step (a time in s, or
/// an element length in m along measured depth).
inline Status check_request(const char* plugin, const RandomRequest& request, std::size_t state_size, bool needs_step) {
  if (request.sample_count == 0) return Status::ok();
  if (request.values == nullptr) return Status::invalid(std::string(plugin) + ": RandomRequest.values is null");
  if (state_size > 0 && request.state == nullptr)
    return Status::invalid(std::string(plugin) + ": RandomRequest.state is null (this input carries state)");
  if (needs_step && !(request.dt > 0.0 && std::isfinite(request.dt))) {
    std::ostringstream out;
    out.precision(17);
    out << plugin << ": RandomRequest.dt = " << request.dt << " (rule: 0 < dt, finite)";
    return Status::invalid(out.str());
  }
  return Status::ok();
}

}  // namespace drillsim::random_inputs
