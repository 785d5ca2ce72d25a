// The summary.json keys of one stationary variable's moments, as the general solvers write them
// (gaussian_closure, stationary_path_integration; docs/benchmarks.md): <prefix>.mean_<unit>,
// <prefix>.second_moment_<unit2>, <prefix>.negative_probability, and against an exact reference each with _exact
// and _relative_error, or _error (absolute) where the exact value is zero: a symmetric density's mean, which
// quadrature gives as round-off of either sign (|mean| below 1e-9 of the rms counts as zero).
#pragma once

#include <cmath>
#include <drillsim/results.hpp>
#include <string>

#include "engines/model/stationary_reference.hpp"

namespace drillsim::model_mc {

/// Whether moment k (0 mean, 1 second moment, 2 P(< 0)) of an exact reference is zero: for the mean, |mean| at or
/// below 1e-9 of the rms (round-off of a symmetric density's quadrature), else exactly 0. A zero exact value has no
/// relative error: the solvers write the absolute error `_error` instead.
inline bool exact_is_zero(const StationaryMoments& exact, std::size_t k) {
  if (k == 0) return std::abs(exact.mean) <= 1e-9 * std::sqrt(exact.second_moment);
  return (k == 1 ? exact.second_moment : exact.negative_probability) == 0.0;
}

inline void write_moments(ResultSink& sink, const std::string& prefix, const StationaryMoments& estimate,
                          const std::string& unit, const std::string& unit2, const StationaryMoments* exact) {
  const double values[] = {estimate.mean, estimate.second_moment, estimate.negative_probability};
  const std::string keys[] = {"mean_" + unit, "second_moment_" + unit2, "negative_probability"};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string key = prefix + "." + keys[k];
    sink.scalar(key, values[k]);
    if (exact == nullptr) continue;
    const double exact_values[] = {exact->mean, exact->second_moment, exact->negative_probability};
    const bool zero = exact_is_zero(*exact, k);
    sink.scalar(key + "_exact", zero ? 0.0 : exact_values[k]);
    if (zero)
      sink.scalar(key + "_error", values[k]);
    else
      sink.scalar(key + "_relative_error", values[k] / exact_values[k] - 1.0);
  }
}

}  // namespace drillsim::model_mc
