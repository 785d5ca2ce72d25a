// Adaptive stopping for Monte Carlo solvers (see drillsim/adaptive_sampling.hpp for the contract).
#include "drillsim/adaptive_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "drillsim/nearest_name.hpp"
#include "drillsim/statistics.hpp"

namespace drillsim::adaptive {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

bool all_met(const std::vector<QuantityOutcome>& quantities) {
  return std::all_of(quantities.begin(), quantities.end(), [](const QuantityOutcome& q) { return q.met; });
}

}  // namespace

void add_parameters(Schema& schema) {
  schema.push_back(texts("adaptive_quantities",
                         "adaptive stopping: per-sample quantities whose standard error of the mean must meet the "
                         "targets (empty: off, exactly `samples` run)")
                       .otherwise(std::vector<std::string>{}));
  schema.push_back(reals("target_standard_error", "unit of each quantity",
                         "adaptive stopping: absolute target on the standard error of the mean, one value for every "
                         "quantity or one per quantity")
                       .otherwise(std::vector<double>{}));
  schema.push_back(real("target_relative_error", "1",
                        "adaptive stopping: target on standard error / |mean| of every quantity (with "
                        "target_standard_error too, both must hold)")
                       .above(0.0)
                       .optional_without_default());
  schema.push_back(
      integer("max_samples", "adaptive stopping: most samples run when the targets are not met (0: 10 x samples)")
          .at_least(0)
          .otherwise(std::int64_t{0}));
  schema.push_back(integer("batch_samples", "adaptive stopping: samples added per batch after the first `samples`")
                       .at_least(1)
                       .otherwise(std::int64_t{1000}));
}

Quantity column(std::string name, std::size_t index) {
  return {std::move(name), [index](const double* row) { return row[index]; }};
}

Settings read_settings(const ParameterSet& p, std::uint64_t samples, const std::vector<std::string>& available) {
  Settings s;
  s.quantities = p.texts("adaptive_quantities");
  const std::vector<double>& absolute = p.reals("target_standard_error");
  const bool relative = p.has("target_relative_error");
  if (!s.enabled()) {
    if (!absolute.empty() || relative)
      throw std::invalid_argument(
          std::string("[solver] ") + (relative ? "target_relative_error" : "target_standard_error") +
          " is set but adaptive_quantities is empty: name the quantities it bounds (valid: " + joined(available) + ")");
    return s;
  }
  for (std::size_t i = 0; i < s.quantities.size(); ++i) {
    const std::string& name = s.quantities[i];
    if (std::find(available.begin(), available.end(), name) == available.end()) {
      throw std::invalid_argument("[solver] adaptive_quantities: unknown quantity '" + name + "'" +
                                  did_you_mean(name, available) + "; valid: " + joined(available));
    }
    if (std::find(s.quantities.begin(), s.quantities.begin() + static_cast<std::ptrdiff_t>(i), name) !=
        s.quantities.begin() + static_cast<std::ptrdiff_t>(i))
      throw std::invalid_argument("[solver] adaptive_quantities: '" + name + "' is named twice");
  }
  if (absolute.empty() && !relative)
    throw std::invalid_argument(
        "[solver] adaptive_quantities is set but no target is: give target_standard_error (in each quantity's "
        "unit) and/or target_relative_error");
  if (!absolute.empty() && absolute.size() != 1 && absolute.size() != s.quantities.size())
    throw std::invalid_argument("[solver] target_standard_error holds " + std::to_string(absolute.size()) +
                                " values for " + std::to_string(s.quantities.size()) +
                                " adaptive_quantities (rule: one value for all, or one per quantity)");
  for (double t : absolute)
    if (!(t > 0.0) || !std::isfinite(t))
      throw std::invalid_argument("[solver] target_standard_error holds " + number(t) + " (rule: finite and > 0)");
  s.standard_error_targets.assign(s.quantities.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < s.quantities.size() && !absolute.empty(); ++i)
    s.standard_error_targets[i] = absolute.size() == 1 ? absolute[0] : absolute[i];
  if (relative) s.relative_error_target = p.real("target_relative_error");
  const auto max = static_cast<std::uint64_t>(p.integer("max_samples"));
  s.max_samples = max == 0 ? 10 * samples : max;
  if (s.max_samples < samples)
    throw std::invalid_argument("[solver] max_samples (" + std::to_string(s.max_samples) + ") is below samples (" +
                                std::to_string(samples) +
                                "), the first batch of adaptive stopping (rule: samples <= max_samples, or 0)");
  s.batch_samples = static_cast<std::uint64_t>(p.integer("batch_samples"));
  return s;
}

QuantityOutcome evaluate(const std::string& name, const std::vector<double>& values, const Settings& settings,
                         std::size_t index) {
  QuantityOutcome q;
  q.name = name;
  q.count = values.size();
  if (!values.empty()) {
    const stats::Moments m = stats::moments(values.data(), values.size());
    q.mean = m.mean;
    q.standard_error = m.mean_stderr;
    q.relative_error = q.standard_error / std::abs(q.mean);
  }
  double target = std::numeric_limits<double>::infinity();
  const double absolute = settings.standard_error_targets[index];
  if (!std::isnan(absolute)) target = std::min(target, absolute);
  if (!std::isnan(settings.relative_error_target))
    target = std::min(target, settings.relative_error_target * std::abs(q.mean));
  q.target = target;
  q.met = q.standard_error <= q.target;  // false for a NaN standard error (fewer than 2 values) or mean
  return q;
}

Status map_samples(StudyContext& context, const Settings& settings, std::uint64_t samples,
                   std::size_t values_per_sample, const SampleKernel& kernel, const std::vector<Quantity>& quantities,
                   std::vector<double>& out, Outcome& outcome) {
  outcome = Outcome{};
  if (!settings.enabled()) {
    DRILLSIM_TRY(context.map_samples(samples, values_per_sample, kernel, out));
    outcome.samples = samples;
    outcome.batches = 1;
    outcome.converged = true;
    return Status::ok();
  }
  std::vector<const Quantity*> watched;
  for (const std::string& name : settings.quantities) {
    auto it = std::find_if(quantities.begin(), quantities.end(), [&](const Quantity& q) { return q.name == name; });
    if (it == quantities.end())
      return Status::failure("adaptive stopping: the solver offers no per-sample value for '" + name + "'");
    watched.push_back(&*it);
  }
  outcome.enabled = true;
  std::vector<std::vector<double>> values(watched.size());
  std::vector<double> batch;
  std::uint64_t done = 0, count = samples;
  while (true) {
    const std::uint64_t offset = done;
    const SampleKernel shifted = [&kernel, offset](std::uint64_t first, std::size_t n, double* rows) {
      return kernel(offset + first, n, rows);
    };
    // The first batch goes straight into `out`; later ones are appended.
    std::vector<double>& target = done == 0 ? out : batch;
    DRILLSIM_TRY(context.map_samples(count, values_per_sample, shifted, target));
    if (done > 0) out.insert(out.end(), batch.begin(), batch.end());
    for (std::size_t q = 0; q < watched.size(); ++q)
      for (std::uint64_t s = done; s < done + count; ++s) {
        const double v = watched[q]->value(out.data() + s * values_per_sample);
        if (std::isfinite(v)) values[q].push_back(v);
      }
    done += count;
    ++outcome.batches;
    outcome.quantities.clear();
    for (std::size_t q = 0; q < watched.size(); ++q)
      outcome.quantities.push_back(evaluate(watched[q]->name, values[q], settings, q));
    outcome.converged = all_met(outcome.quantities);
    if (outcome.converged || done >= settings.max_samples) break;
    count = std::min(settings.batch_samples, settings.max_samples - done);
  }
  outcome.samples = done;
  return Status::ok();
}

void report(StudyContext& context, const Outcome& outcome) {
  if (!outcome.enabled) return;
  ResultSink& sink = context.results();
  sink.scalar("adaptive.samples", static_cast<double>(outcome.samples));
  sink.scalar("adaptive.batches", static_cast<double>(outcome.batches));
  sink.scalar("adaptive.converged", outcome.converged ? 1.0 : 0.0);
  std::string unmet;
  for (const QuantityOutcome& q : outcome.quantities) {
    const std::string key = "adaptive." + q.name + ".";
    sink.scalar(key + "standard_error", q.standard_error);
    sink.scalar(key + "relative_error", q.relative_error);
    sink.scalar(key + "target", q.target);
    sink.scalar(key + "mean", q.mean);
    sink.scalar(key + "count", static_cast<double>(q.count));
    if (!q.met)
      unmet += (unmet.empty() ? "" : ", ") + q.name + " (standard error " + number(q.standard_error) + ", target " +
               number(q.target) + ")";
  }
  if (!outcome.converged)
    context.warn("adaptive stopping: max_samples = " + std::to_string(outcome.samples) +
                 " reached before the target was met for " + unmet +
                 "; raise max_samples or loosen the target (summary: adaptive.converged = 0)");
}

}  // namespace drillsim::adaptive
