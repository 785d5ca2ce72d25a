// Random input `ornstein_uhlenbeck`: the stationary Gauss-Markov process dx = -(x - m) / tau dt +
// std sqrt(2 / tau) dW, with autocorrelation exp(-|lag| / tau) and spectrum S(w) = (std^2 tau / pi) /
// (1 + w^2 tau^2). Sampled by its exact transition (no time-discretisation error, any step, even a variable one):
//   x_0 = m + std U_0 (the stationary law),
//   x_{k+1} = m + (x_k - m) exp(-dt / tau) + std sqrt(1 - exp(-2 dt / tau)) U_{k+1},
// U_k standard normal. The marginal law is N(m, std^2) at every step, so mean() and variance() do not depend
// on dt.
//
// Along measured depth (issue 3's correlated friction field) the "time" is the measured depth: dt is then
// the element length in m, `correlation_time` is the correlation length in m, and step is the element
// index. The friction of two elements a distance L apart then has correlation exp(-L / tau); as tau -> 0
// the elements become independent and as tau -> infinity the field is one random variable.
// State: the previous value, one double per sample.
#include <cmath>
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/sdk.hpp>
#include <string>

namespace {

class OrnsteinUhlenbeck final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("mean", "(unit)", "stationary mean m").otherwise(0.0),
        drillsim::real("std", "(unit)", "stationary standard deviation").at_least(0.0),
        drillsim::real("correlation_time", "s",
                       "tau in exp(-|lag| / tau); a correlation length in m when the process runs along measured depth")
            .above(0.0),
        drillsim::text("unit", "SI unit of the values").otherwise(std::string("1")),
    };
  }

  explicit OrnsteinUhlenbeck(const drillsim::ParameterSet& p)
      : mean_(p.real("mean")), std_(p.real("std")), tau_(p.real("correlation_time")), unit_(p.text("unit")) {
    drillsim::random_inputs::enforce_ranges(schema(), p);
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::process;
  bool is_process() const noexcept override { return true; }
  std::size_t state_size() const noexcept override { return 1; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double) const noexcept override { return mean_; }
  double variance(double) const noexcept override { return std_ * std_; }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("ornstein_uhlenbeck", request, 1, request.step > 0));
    drillsim::VariateKey key{request.seed, request.stream, request.first_sample, request.step};
    if (request.step == 0) {
      for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample) {
        request.values[i] = mean_ + std_ * drillsim::standard_normal(key);
        request.state[i] = request.values[i];
      }
      return drillsim::Status::ok();
    }
    const double ratio = request.dt / tau_;
    const double decay = std::exp(-ratio);
    const double innovation = std_ * std::sqrt(-std::expm1(-2.0 * ratio));  // expm1: exact for dt << tau
    for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample) {
      request.values[i] = mean_ + (request.state[i] - mean_) * decay + innovation * drillsim::standard_normal(key);
      request.state[i] = request.values[i];
    }
    return drillsim::Status::ok();
  }

 private:
  double mean_, std_, tau_;
  std::string unit_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(OrnsteinUhlenbeck, "ornstein_uhlenbeck", "1.0.0",
                       "stationary Ornstein-Uhlenbeck process (exact transition); also an exponentially correlated "
                       "field along measured depth")
