// Random input `uniform`: U(lower, upper), e.g. a friction coefficient known only to lie in a range.
// Value lower + (upper - lower) U with the key's uniform U.
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/sdk.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

class Uniform final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("lower", "(unit)", "lower end of the interval"),
        drillsim::real("upper", "(unit)", "upper end of the interval (upper > lower)"),
        drillsim::text("unit", "SI unit of the values").otherwise(std::string("1")),
    };
  }

  explicit Uniform(const drillsim::ParameterSet& p)
      : lower_(p.real("lower")), upper_(p.real("upper")), unit_(p.text("unit")) {
    drillsim::random_inputs::enforce_ranges(schema(), p);
    if (!(upper_ > lower_)) {
      std::ostringstream out;
      out.precision(17);
      out << "parameters 'upper' = " << upper_ << " and 'lower' = " << lower_ << " break the rule upper > lower";
      throw std::invalid_argument(out.str());
    }
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::variable;
  bool is_process() const noexcept override { return false; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double) const noexcept override { return 0.5 * (lower_ + upper_); }
  double variance(double) const noexcept override { return (upper_ - lower_) * (upper_ - lower_) / 12.0; }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("uniform", request, 0, false));
    const double width = upper_ - lower_;
    drillsim::VariateKey key{request.seed, request.stream, request.first_sample, request.step};
    for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample)
      request.values[i] = lower_ + width * drillsim::uniforms(key)[0];
    return drillsim::Status::ok();
  }

 private:
  double lower_, upper_;
  std::string unit_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Uniform, "uniform", "1.0.0", "uniform random variable on (lower, upper)")
