// Adaptive stopping for Monte Carlo solvers: run more samples until the standard error of the mean of named
// per-sample quantities meets a target, or a maximum sample count is reached.
//
// A solver appends add_parameters() to its schema, reads them with read_settings() in its constructor (so a
// misspelt quantity is refused before anything runs), calls adaptive::map_samples() where it would call
// StudyContext::map_samples(), and writes the outcome with report().
//
// Reproducibility: the batches are [0, samples), then batch_samples more at a time (the last one cut at
// max_samples), and each batch's kernel sees global sample indices. The boundaries depend on the config
// alone and the stopping test reads the outputs in sample order, so the sample count at which a run stops,
// and every output, are the same for any thread count, block size or MPI layout.
//
// With adaptive_quantities empty (the default) map_samples() is exactly one StudyContext::map_samples() call
// over `samples` and report() writes nothing, so such a run is bit-identical to a solver without the option.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "drillsim/parameters.hpp"
#include "drillsim/solver.hpp"
#include "drillsim/status.hpp"

namespace drillsim::adaptive {

/// Appends adaptive_quantities, target_standard_error, target_relative_error, max_samples and batch_samples.
void add_parameters(Schema& schema);

/// A per-sample value the stopping rule watches. `value` reads it from one sample's row of the map_samples
/// output (values_per_sample doubles). A non-finite value means "undefined for this sample" (e.g. no complete
/// stick-slip cycle): such samples are left out of that quantity's mean and standard error, as a solver's own
/// statistics of the same quantity leave them out.
struct Quantity {
  std::string name;  // ends in its SI unit, like a summary key ("hookload_surface_N")
  std::function<double(const double* row)> value;
};

/// The quantity held in column `index` of each row.
Quantity column(std::string name, std::size_t index);

struct Settings {
  std::vector<std::string> quantities;  // empty: adaptive stopping is off
  /// Per quantity (same order): the absolute target on the standard error, NaN when none was given.
  std::vector<double> standard_error_targets;
  double relative_error_target = std::numeric_limits<double>::quiet_NaN();  // on standard error / |mean|
  std::uint64_t max_samples = 0;
  std::uint64_t batch_samples = 0;

  [[nodiscard]] bool enabled() const noexcept { return !quantities.empty(); }
};

/// Reads the add_parameters() values of a solver's table. `samples` is the solver's first batch and
/// `available` the names of the quantities it offers. Throws std::invalid_argument with a message naming
/// `[solver] <key>`: an unknown or repeated quantity (with the valid names and the nearest one), quantities
/// without any target, a target without quantities, a target list whose length is neither 1 nor the number
/// of quantities, a non-positive target, max_samples below samples.
Settings read_settings(const ParameterSet& parameters, std::uint64_t samples,
                       const std::vector<std::string>& available);

struct QuantityOutcome {
  std::string name;
  std::size_t count = 0;  // samples with a finite value
  double mean = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();  // std (n - 1) / sqrt(count)
  double relative_error = std::numeric_limits<double>::quiet_NaN();  // standard_error / |mean|
  /// The standard error to reach: the smaller of the absolute target and relative target x |mean| (both must
  /// hold when both are given).
  double target = std::numeric_limits<double>::quiet_NaN();
  bool met = false;  // standard_error <= target (false while the standard error is undefined)
};

struct Outcome {
  bool enabled = false;
  bool converged = false;
  std::uint64_t samples = 0;  // samples run
  std::size_t batches = 0;
  std::vector<QuantityOutcome> quantities;  // in the order of Settings::quantities
};

/// Mean and standard error of `values` (a quantity's finite values in sample order) against the targets of
/// settings.quantities[index].
QuantityOutcome evaluate(const std::string& name, const std::vector<double>& values, const Settings& settings,
                         std::size_t index);

/// Runs `kernel` over [0, samples) and then, while some target is not met and fewer than max_samples ran,
/// over the next batch_samples, appending each batch's rows to `out` (resized to samples run x
/// values_per_sample). `quantities` must contain every name in settings.quantities (others are ignored).
/// Disabled settings: one context.map_samples(samples, ...) call. A failing or cancelled batch returns its
/// status.
Status map_samples(StudyContext& context, const Settings& settings, std::uint64_t samples,
                   std::size_t values_per_sample, const SampleKernel& kernel, const std::vector<Quantity>& quantities,
                   std::vector<double>& out, Outcome& outcome);

/// Writes adaptive.samples, adaptive.batches, adaptive.converged (0/1) and per quantity
/// adaptive.<name>.{standard_error, relative_error, target, mean, count}, and warns through context.warn when
/// max_samples stopped the run before every target held. Writes nothing when the outcome is not enabled.
void report(StudyContext& context, const Outcome& outcome);

}  // namespace drillsim::adaptive
