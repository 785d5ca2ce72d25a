// Post-processor `moments`: mean, standard deviation, skewness and kurtosis of every selected SampleSet,
// each with its standard error (seed ch 6, Fig 6.7b lists these four for the surface hoisting drag).
//
// Summary keys, for a set named <set> (whose name already ends in its unit suffix, e.g. hookload_surface_N):
//   <set>.mean, <set>.std, <set>.minimum, <set>.maximum      in the set's unit
//   <set>.skewness, <set>.kurtosis                          dimensionless; kurtosis is 3 for a normal law
//   <set>.mean_stderr, <set>.std_stderr                     in the set's unit
//   <set>.skewness_stderr, <set>.kurtosis_stderr            dimensionless, NORMAL-THEORY standard errors
//   <set>.samples                                           sample count
// Statistics that are undefined for the data (the std of one sample, the skewness of constant data) are
// not written. Formulas: drillsim/statistics.hpp.
#include <cmath>
#include <drillsim/sample_sets.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <string>
#include <vector>

namespace {

class MomentsPostProcessor final : public drillsim::PostProcessor {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::texts("quantities", "names of the SampleSets to analyse; empty = every set the solver publishes")
            .otherwise(std::vector<std::string>{}),
    };
  }

  explicit MomentsPostProcessor(const drillsim::ParameterSet& p) : quantities_(p.texts("quantities")) {}

  drillsim::Status analyse(const std::vector<drillsim::SampleSet>& sets, drillsim::ResultSink& sink) noexcept override {
    try {
      std::vector<const drillsim::SampleSet*> selected;
      DRILLSIM_TRY(drillsim::post::select_sets("moments", sets, quantities_, selected));
      for (const drillsim::SampleSet* set : selected) {
        if (set->values.empty()) return drillsim::Status::invalid("moments: set '" + set->name + "' has no samples");
        drillsim::stats::Moments m;
        try {
          m = drillsim::stats::moments(set->values.data(), set->values.size());
        } catch (const std::invalid_argument& error) {
          return drillsim::Status::invalid("moments: set '" + set->name + "': " + error.what());
        }
        const std::string& key = set->name;
        auto put = [&](const char* suffix, double value) {
          if (std::isfinite(value)) sink.scalar(key + "." + suffix, value);
        };
        put("samples", static_cast<double>(m.count));
        put("mean", m.mean);
        put("std", m.std);
        put("skewness", m.skewness);
        put("kurtosis", m.kurtosis);
        put("minimum", m.minimum);
        put("maximum", m.maximum);
        put("mean_stderr", m.mean_stderr);
        put("std_stderr", m.std_stderr);
        put("skewness_stderr", m.skewness_stderr);
        put("kurtosis_stderr", m.kurtosis_stderr);
      }
      return drillsim::Status::ok();
    } catch (const std::exception& error) {
      return drillsim::Status::failure(std::string("moments: ") + error.what());
    }
  }

 private:
  std::vector<std::string> quantities_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(MomentsPostProcessor, "moments", "1.0.0",
                       "mean, std, skewness, kurtosis (3 = normal) of each SampleSet with standard errors "
                       "(skewness/kurtosis errors are normal-theory)")
