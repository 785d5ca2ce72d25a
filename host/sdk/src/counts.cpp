#include "drillsim/counts.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "drillsim/plugin.hpp"

namespace drillsim {

namespace {

std::string text(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

double checked_ratio(double total, double step, const std::string& key, const std::string& what,
                     std::uint64_t max_count) {
  const double ratio = total / step;
  if (!std::isfinite(ratio) || !(ratio > 0.0))
    throw ParameterError(key, what + " = " + text(total) + " / " + text(step) + " is not a positive finite count");
  if (ratio > static_cast<double>(max_count))
    throw ParameterError(key, what + " = " + text(ratio) + " is more than " + std::to_string(max_count) +
                                  " (rule: a count no run can reach is a typo; check the units and exponent)");
  return ratio;
}

}  // namespace

std::uint64_t whole_count(double total, double step, const std::string& key, const std::string& what,
                          std::uint64_t max_count) {
  const double ratio = checked_ratio(total, step, key, what, max_count);
  const double whole = std::round(ratio);
  if (ratio < 1.0 - 1e-9)
    throw ParameterError(key, what + " = " + text(ratio) +
                                  " is below 1: the step is longer than the span (rule: at "
                                  "least one whole step)");
  if (std::abs(ratio - whole) > 1e-9 * whole)
    throw ParameterError(key, what + " = " + text(ratio) + " is not a whole number (rule: within a relative 1e-9)");
  return static_cast<std::uint64_t>(whole);
}

std::uint64_t rounded_count(double total, double step, const std::string& key, const std::string& what,
                            std::uint64_t max_count) {
  const double whole = std::round(checked_ratio(total, step, key, what, max_count));
  if (whole < 1.0) throw ParameterError(key, what + " = " + text(total / step) + " rounds to 0 (rule: at least 1)");
  return static_cast<std::uint64_t>(whole);
}

std::uint64_t checked_product(std::uint64_t count, std::uint64_t size, const std::string& key,
                              const std::string& what) {
  if (size != 0 && count > std::numeric_limits<std::uint64_t>::max() / size)
    throw ParameterError(
        key, what + ": " + std::to_string(count) + " x " + std::to_string(size) + " does not fit in 64 bits");
  return count * size;
}

}  // namespace drillsim
