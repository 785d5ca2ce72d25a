// Post-processor `percentiles`: sample percentiles of every selected SampleSet with standard errors.
//
// Summary keys, for a set <set> and level q (written as 100 q with '_' for the decimal point, because a
// '.' nests in summary.json): <set>.p5, <set>.p50, <set>.p97_5, ... in the set's unit, and
// <set>.p5_stderr, ... (asymptotic sqrt(q(1-q)/n) / f(x_q) with a kernel density estimate of f; not
// written for q = 0 or 1, where that formula does not apply). Formulas: drillsim/statistics.hpp.
#include <cmath>
#include <cstdio>
#include <drillsim/sample_sets.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

std::string level_key(double q) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "p%.10g", 100.0 * q);
  std::string key = buffer;
  for (char& c : key) {
    if (c == '.') c = '_';
  }
  return key;
}

class PercentilesPostProcessor final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::texts("quantities", "names of the SampleSets to analyse; empty = every set the solver publishes")
            .otherwise(std::vector<std::string>{}),
        drillsim::reals("levels", "1", "percentile levels q, each 0 <= q <= 1 (0.05 gives key p5)")
            .within(0.0, 1.0)
            .otherwise(std::vector<double>{0.05, 0.5, 0.95}),
    };
  }

  explicit PercentilesPostProcessor(const drillsim::ParameterSet& p)
      : quantities_(p.texts("quantities")), levels_(p.reals("levels")) {
    if (levels_.empty()) throw std::invalid_argument("percentiles: 'levels' must list at least one level, got []");
    for (double q : levels_) {
      if (!(q >= 0.0 && q <= 1.0)) {
        throw std::invalid_argument("percentiles: every entry of 'levels' must satisfy 0 <= q <= 1, got " +
                                    drillsim::post::short_number(q));
      }
    }
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (level_key(levels_[i]) == level_key(levels_[j])) {
          throw std::invalid_argument("percentiles: 'levels' lists the level " +
                                      drillsim::post::short_number(levels_[i]) + " twice");
        }
      }
    }
  }

  drillsim::Status analyse(const std::vector<drillsim::SampleSet>& sets, drillsim::ResultSink& sink) noexcept override {
    try {
      std::vector<const drillsim::SampleSet*> selected;
      DRILLSIM_TRY(drillsim::post::select_sets("percentiles", sets, quantities_, selected));
      for (const drillsim::SampleSet* set : selected) {
        drillsim::stats::Percentiles result;
        try {
          result = drillsim::stats::percentiles(set->values.data(), set->values.size(), levels_);
        } catch (const std::invalid_argument& error) {
          return drillsim::Status::invalid("percentiles: set '" + set->name + "': " + error.what());
        }
        for (std::size_t k = 0; k < levels_.size(); ++k) {
          const std::string key = set->name + "." + level_key(levels_[k]);
          sink.scalar(key, result.values[k]);
          if (std::isfinite(result.standard_errors[k])) sink.scalar(key + "_stderr", result.standard_errors[k]);
        }
      }
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure(std::string("percentiles: ") + error.what());
    }
  }

 private:
  std::vector<std::string> quantities_;
  std::vector<double> levels_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(PercentilesPostProcessor, "percentiles", "1.0.0",
                       "sample percentiles (type 7) of each SampleSet with kernel-density standard errors")
