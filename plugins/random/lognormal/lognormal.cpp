// Random input `lognormal`: a positive random variable X = exp(mu + sigma U), U standard normal, given by the
// mean and standard deviation of X itself (not of log X), e.g. a positive friction coefficient or rock
// strength with a known scatter. The log-parameters follow from E[X] = exp(mu + sigma^2 / 2) and
// Var[X] = (exp(sigma^2) - 1) E[X]^2:
//   sigma^2 = log(1 + (std / mean)^2),   mu = log(mean) - sigma^2 / 2,
// so mean() and variance() are exactly the given mean and std^2.
#include <cmath>
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/sdk.hpp>
#include <string>

namespace {

class Lognormal final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("mean", "(unit)", "mean of the variable (not of its logarithm)").above(0.0),
        drillsim::real("std", "(unit)", "standard deviation of the variable; 0 gives the constant mean").at_least(0.0),
        drillsim::text("unit", "SI unit of the values").otherwise(std::string("1")),
    };
  }

  explicit Lognormal(const drillsim::ParameterSet& p)
      : mean_(p.real("mean")), std_(p.real("std")), unit_(p.text("unit")) {
    drillsim::random_inputs::enforce_ranges(schema(), p);
    const double ratio = std_ / mean_;
    const double log_variance = std::log1p(ratio * ratio);  // log1p: exact for a small coefficient of variation
    log_std_ = std::sqrt(log_variance);
    log_mean_ = std::log(mean_) - 0.5 * log_variance;
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::variable;
  bool is_process() const noexcept override { return false; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double) const noexcept override { return mean_; }
  double variance(double) const noexcept override { return std_ * std_; }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("lognormal", request, 0, false));
    drillsim::VariateKey key{request.seed, request.stream, request.first_sample, request.step};
    for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample)
      request.values[i] = std::exp(log_mean_ + log_std_ * drillsim::standard_normal(key));
    return drillsim::Status::ok();
  }

 private:
  double mean_, std_;
  std::string unit_;
  double log_mean_ = 0.0, log_std_ = 0.0;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Lognormal, "lognormal", "1.0.0",
                       "lognormal random variable given by its own mean and standard deviation")
