// Random input `bernoulli`: a 0/1 random variable with P(1) = p, e.g. whether a drillstring element touches
// the wellbore (chapter 6, strategy 2: contact with probability p in the curved sections).
// Value 1 when the key's uniform U (in (0, 1]: open_unit rounds its top word to exactly 1) is at most p, so
// P(1) = p up to the 2^-53 grid of U, p = 0 never gives 1, p = 1 always does, and each key maps to one value.
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/sdk.hpp>
#include <string>

namespace {

class Bernoulli final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() { return {drillsim::real("p", "1", "probability of the value 1").within(0.0, 1.0)}; }

  explicit Bernoulli(const drillsim::ParameterSet& parameters) : probability_(parameters.real("p")) {
    drillsim::random_inputs::enforce_ranges(schema(), parameters);
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::variable;
  bool is_process() const noexcept override { return false; }
  const char* unit() const noexcept override { return "1"; }
  double mean(double) const noexcept override { return probability_; }
  double variance(double) const noexcept override { return probability_ * (1.0 - probability_); }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("bernoulli", request, 0, false));
    drillsim::VariateKey key{request.seed, request.stream, request.first_sample, request.step};
    for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample)
      request.values[i] = drillsim::uniforms(key)[0] <= probability_ ? 1.0 : 0.0;
    return drillsim::Status::ok();
  }

 private:
  double probability_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Bernoulli, "bernoulli", "1.0.0", "0/1 random variable with P(1) = p")
