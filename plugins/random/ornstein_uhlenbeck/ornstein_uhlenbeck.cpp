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
//
// `generator` picks the normals U_k: "scalar" (default) is standard_normal(key), Philox4x64-10 and Box-Muller per
// key; "block" is fill_standard_normals of drillsim/random_block.hpp, the vectorised Philox4x32-10 and Box-Muller
// over the request's block of samples at one step (several times faster). Both are pure functions of (seed,
// stream, sample, step) but give different values (docs/seed-deviations.md): "block" matches the `gaussian`
// input's generator = "block", so a field along measured depth and its i.i.d. twin share their normals.
#include <cmath>
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <sstream>
#include <stdexcept>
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
        drillsim::choice("generator", {"scalar", "block"},
                         "normals: scalar (Philox4x64 and Box-Muller per key) or block (vectorised Philox4x32 and "
                         "Box-Muller over a block of samples, fill_standard_normals; other values)")
            .otherwise(std::string("scalar")),
    };
  }

  explicit OrnsteinUhlenbeck(const drillsim::ParameterSet& p)
      : mean_(p.real("mean")),
        std_(p.real("std")),
        tau_(p.real("correlation_time")),
        unit_(p.text("unit")),
        block_(p.text("generator") == "block") {
    drillsim::random_inputs::enforce_ranges(schema(), p);
    // The host's check refuses another name; a plugin made directly (tests, Python) must not read it as scalar.
    if (p.text("generator") != "scalar" && !block_) {
      std::ostringstream out;
      out << "parameter 'generator' = \"" << p.text("generator") << "\" is not one of \"scalar\", \"block\"";
      throw std::invalid_argument(out.str());
    }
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
    // The normals U_k first, into the values (the block generator fills the whole block in one call).
    if (block_) {
      drillsim::fill_standard_normals(key, request.sample_count, request.values);
    } else {
      for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample)
        request.values[i] = drillsim::standard_normal(key);
    }
    if (request.step == 0) {
      for (std::size_t i = 0; i < request.sample_count; ++i) {
        request.values[i] = mean_ + std_ * request.values[i];
        request.state[i] = request.values[i];
      }
      return drillsim::Status::ok();
    }
    const double ratio = request.dt / tau_;
    const double decay = std::exp(-ratio);
    const double innovation = std_ * std::sqrt(-std::expm1(-2.0 * ratio));  // expm1: exact for dt << tau
    for (std::size_t i = 0; i < request.sample_count; ++i) {
      request.values[i] = mean_ + (request.state[i] - mean_) * decay + innovation * request.values[i];
      request.state[i] = request.values[i];
    }
    return drillsim::Status::ok();
  }

 private:
  double mean_, std_, tau_;
  std::string unit_;
  bool block_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(OrnsteinUhlenbeck, "ornstein_uhlenbeck", "1.0.0",
                       "stationary Ornstein-Uhlenbeck process (exact transition); also an exponentially correlated "
                       "field along measured depth")
