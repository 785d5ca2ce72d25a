// Random input `gaussian`: a normal random variable N(mean, std^2), optionally truncated to [lower, upper],
// e.g. the random static friction coefficient of chapter 4 or a friction coefficient along the well of
// chapter 6, where truncation keeps a physical coefficient non-negative.
//
// `mean` and `std` are those of the parent normal; mean() and variance() return the exact moments of the
// values actually drawn, i.e. of the truncated law when bounds are given:
//   E = mean + std (phi(a) - phi(b)) / Z,  Var = std^2 [1 + (a phi(a) - b phi(b)) / Z - ((phi(a) - phi(b)) / Z)^2]
// with a = (lower - mean) / std, b = (upper - mean) / std, Z = Phi(b) - Phi(a).
// Untruncated values come from the SDK's Box-Muller normal; truncated ones from the inverse CDF of one uniform
// (never rejection), so in both cases each random key maps to exactly one value.
// `generator` picks the untruncated normal: "scalar" (default) is standard_normal(key), Philox4x64-10 and
// Box-Muller per key (~41 ns); "block" is fill_standard_normals of drillsim/random_block.hpp, the vectorised
// Philox4x32-10 and Box-Muller over the block of samples at one step (~6 ns with AVX2). Both are pure
// functions of (seed, stream, sample, step) but give different values: "block" is for callers drawing many
// values per sample (the soft-string Monte Carlo, one per element); the default keeps every other result.
#include <drillsim/parameter_ranges.hpp>
#include <drillsim/random_block.hpp>
#include <drillsim/sdk.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "normal_distribution.hpp"

namespace {

using drillsim::random_inputs::TruncatedStandardNormal;

class Gaussian final : public drillsim::RandomInput {
 public:
  static drillsim::Schema schema() {
    return {
        drillsim::real("mean", "(unit)", "mean of the (parent, untruncated) normal law"),
        drillsim::real("std", "(unit)", "standard deviation of the parent normal law; 0 gives the constant mean")
            .at_least(0.0),
        drillsim::real("lower", "(unit)", "lower truncation bound (none if absent)").optional_without_default(),
        drillsim::real("upper", "(unit)", "upper truncation bound (none if absent)").optional_without_default(),
        drillsim::text("unit", "SI unit of the values").otherwise(std::string("1")),
        drillsim::choice("generator", {"scalar", "block"},
                         "untruncated normals: scalar (Philox4x64 and Box-Muller per key) or block (vectorised "
                         "Philox4x32 and Box-Muller over a block of samples, fill_standard_normals; other values)")
            .otherwise(std::string("scalar")),
    };
  }

  explicit Gaussian(const drillsim::ParameterSet& p)
      : mean_(p.real("mean")),
        std_(p.real("std")),
        lower_(p.has("lower") ? p.real("lower") : -std::numeric_limits<double>::infinity()),
        upper_(p.has("upper") ? p.real("upper") : std::numeric_limits<double>::infinity()),
        truncated_(p.has("lower") || p.has("upper")),
        unit_(p.text("unit")),
        block_(p.text("generator") == "block"),
        law_(standardised(lower_), standardised(upper_)) {
    drillsim::random_inputs::enforce_ranges(schema(), p);
    std::ostringstream out;
    out.precision(17);
    if (p.has("lower") && p.has("upper") && !(upper_ > lower_)) {
      out << "parameters 'upper' = " << upper_ << " and 'lower' = " << lower_ << " break the rule upper > lower";
      throw std::invalid_argument(out.str());
    }
    if (std_ == 0.0 && !(lower_ <= mean_ && mean_ <= upper_)) {
      out << "parameter 'mean' = " << mean_ << " lies outside the truncation interval ['lower', 'upper'] = [" << lower_
          << ", " << upper_ << "] while 'std' = 0: the law would have no mass";
      throw std::invalid_argument(out.str());
    }
    // The host's check refuses another name; a plugin made directly (tests, Python) must not read it as scalar.
    if (p.text("generator") != "scalar" && !block_) {
      out << "parameter 'generator' = \"" << p.text("generator") << "\" is not one of \"scalar\", \"block\"";
      throw std::invalid_argument(out.str());
    }
    if (block_ && truncated_) {
      out << "parameter 'generator' = \"block\" draws untruncated normals; a truncated law ('lower' or 'upper' "
             "given) inverts one uniform per key: use generator = \"scalar\" (the default)";
      throw std::invalid_argument(out.str());
    }
    // Below ~1e-200 the far-tail quantiles lose their refinement step; such an interval is a config mistake.
    if (truncated_ && std_ > 0.0 && !(law_.mass() > 1e-200)) {
      out << "the truncation interval ['lower', 'upper'] = [" << lower_ << ", " << upper_ << "] holds probability "
          << law_.mass() << " of N('mean' = " << mean_ << ", 'std' = " << std_ << "^2) (rule: more than 1e-200)";
      throw std::invalid_argument(out.str());
    }
  }

  static constexpr drillsim::RandomNature nature = drillsim::RandomNature::variable;
  bool is_process() const noexcept override { return false; }
  const char* unit() const noexcept override { return unit_.c_str(); }
  double mean(double) const noexcept override { return truncated_ && std_ > 0.0 ? mean_ + std_ * law_.mean() : mean_; }
  double variance(double) const noexcept override {
    return truncated_ && std_ > 0.0 ? std_ * std_ * law_.variance() : std_ * std_;
  }

  drillsim::Status draw(const drillsim::RandomRequest& request) const noexcept override {
    DRILLSIM_TRY(drillsim::random_inputs::check_request("gaussian", request, 0, false));
    drillsim::VariateKey key{request.seed, request.stream, request.first_sample, request.step};
    if (truncated_ && std_ > 0.0) {
      for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample)
        request.values[i] = mean_ + std_ * law_.sample(drillsim::uniforms(key)[0]);
    } else if (block_) {
      drillsim::fill_standard_normals(key, request.sample_count, request.values);
      for (std::size_t i = 0; i < request.sample_count; ++i) request.values[i] = mean_ + std_ * request.values[i];
    } else {
      for (std::size_t i = 0; i < request.sample_count; ++i, ++key.sample)
        request.values[i] = mean_ + std_ * drillsim::standard_normal(key);
    }
    return drillsim::Status::ok();
  }

 private:
  double standardised(double bound) const noexcept { return std_ > 0.0 ? (bound - mean_) / std_ : 0.0; }

  double mean_, std_, lower_, upper_;
  bool truncated_;
  std::string unit_;
  bool block_;
  TruncatedStandardNormal law_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(Gaussian, "gaussian", "1.0.0",
                       "normal random variable N(mean, std^2), optionally truncated to [lower, upper] by inverse CDF")
