// Distributions of the values against the exact CDFs: one-sample Kolmogorov-Smirnov at alpha = 1e-3
// (critical value 1.95 / sqrt(n)); Bernoulli frequencies within 4 standard errors; accuracy of the inverse
// normal CDF the truncated Gaussian samples with.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <sstream>

#include "plugins/random/gaussian/normal_distribution.hpp"
#include "random/random_test_support.hpp"

namespace rt = drillsim::test::random;

namespace {

constexpr std::size_t sample_count = 20000;

void check_ks(const std::string& label, const std::vector<double>& values, const std::function<double(double)>& cdf) {
  const double d = rt::ks_statistic(values, cdf), critical = rt::ks_critical(values.size());
  std::ostringstream line;
  line << label << ": KS D = " << d << " (critical " << critical << ", n = " << values.size() << ")";
  rt::report(line.str());
  INFO(line.str());
  CHECK(d < critical);
}

std::function<double(double)> normal_cdf(double mean, double std) {
  return [=](double x) { return rt::phi_cdf((x - mean) / std); };
}

std::function<double(double)> truncated_cdf(double mean, double std, double lower, double upper) {
  return [=](double x) {
    const double fa = rt::phi_cdf((lower - mean) / std), fb = rt::phi_cdf((upper - mean) / std);
    return std::clamp((rt::phi_cdf((x - mean) / std) - fa) / (fb - fa), 0.0, 1.0);
  };
}

/// Upper-tail form of the truncated CDF, 1 - Q(x)/..., exact where Phi would round to 1.
std::function<double(double)> upper_tail_truncated_cdf(double lower, double upper) {
  return [=](double z) {
    auto q = [](double t) { return 0.5 * std::erfc(t / std::sqrt(2.0)); };
    return std::clamp((q(lower) - q(z)) / (q(lower) - q(upper)), 0.0, 1.0);
  };
}

std::uint64_t stream_id_of(double p) { return 200 + static_cast<std::uint64_t>(p * 1000.0); }

}  // namespace

TEST_CASE("gaussian: KS against the normal and truncated normal CDFs", "[random]") {
  const double inf = std::numeric_limits<double>::infinity();
  {
    auto law = rt::make("gaussian", {{"mean", 0.3}, {"std", 0.05}});
    check_ks("gaussian plain", rt::draw_values(*law, sample_count, 1.0, 0, 1, 101), normal_cdf(0.3, 0.05));
  }
  struct Case {
    std::string label;
    double lower, upper;
  };
  // Each case on its own stream: a CDF inversion of shared uniforms would repeat the same KS statistic.
  std::uint64_t stream = 102;
  for (const Case& c : {Case{"[0.25, 0.4]", 0.25, 0.4}, Case{"[0.3, inf)", 0.3, inf}, Case{"(-inf, 0.25]", -inf, 0.25},
                        Case{"[0.45, 0.5]", 0.45, 0.5}}) {
    std::map<std::string, drillsim::Value> parameters{{"mean", 0.3}, {"std", 0.05}};
    if (std::isfinite(c.lower)) parameters["lower"] = c.lower;
    if (std::isfinite(c.upper)) parameters["upper"] = c.upper;
    auto law = rt::make("gaussian", parameters);
    const auto values = rt::draw_values(*law, sample_count, 1.0, 0, 1, stream++);
    for (double v : values) REQUIRE((v >= c.lower && v <= c.upper));
    check_ks("gaussian truncated " + c.label, values, truncated_cdf(0.3, 0.05, c.lower, c.upper));
  }
  {
    // Deep upper tail [8, 9] sd: Phi rounds to 1 there, so sampling must use the upper-tail form.
    auto law = rt::make("gaussian", {{"mean", 0.0}, {"std", 1.0}, {"lower", 8.0}, {"upper", 9.0}});
    const auto values = rt::draw_values(*law, sample_count, 1.0, 0, 1, stream++);
    for (double v : values) REQUIRE((v >= 8.0 && v <= 9.0));
    check_ks("gaussian truncated [8, 9] sd", values, upper_tail_truncated_cdf(8.0, 9.0));
  }
}

TEST_CASE("uniform and lognormal: KS against their CDFs", "[random]") {
  auto uniform = rt::make("uniform", {{"lower", 0.2}, {"upper", 0.5}});
  check_ks("uniform [0.2, 0.5]", rt::draw_values(*uniform, sample_count, 1.0, 0, 1, 111),
           [](double x) { return std::clamp((x - 0.2) / 0.3, 0.0, 1.0); });

  const double mean = 0.3, std = 0.1;
  const double log_variance = std::log(1.0 + std * std / (mean * mean));
  const double log_mean = std::log(mean) - 0.5 * log_variance;
  auto lognormal = rt::make("lognormal", {{"mean", mean}, {"std", std}});
  const auto values = rt::draw_values(*lognormal, sample_count, 1.0, 0, 1, 112);
  for (double v : values) REQUIRE(v > 0.0);
  check_ks("lognormal mean 0.3 std 0.1", values,
           [=](double x) { return rt::phi_cdf((std::log(x) - log_mean) / std::sqrt(log_variance)); });
}

TEST_CASE("processes: normalised marginals are standard normal", "[random]") {
  const double dt = 2e-4;
  auto noise = rt::make("white_noise", {{"S0", 15.0}, {"mean", -1.0}});
  std::vector<double> values = rt::draw_values(*noise, sample_count, dt, 5);
  for (double& v : values) v = (v - noise->mean(dt)) / std::sqrt(noise->variance(dt));
  check_ks("white_noise normalised", values, normal_cdf(0.0, 1.0));

  auto ou = rt::make("ornstein_uhlenbeck", {{"mean", 0.3}, {"std", 0.05}, {"correlation_time", 1.0}});
  check_ks("ornstein_uhlenbeck step 20", rt::draw_paths(*ou, 1, 2, sample_count, 21, {0.4})[20], normal_cdf(0.3, 0.05));

  auto kt = rt::make("kanai_tajimi", {{"S0", 1.0}, {"omega_g", 15.6}, {"zeta_g", 0.6}});
  check_ks("kanai_tajimi step 20", rt::draw_paths(*kt, 1, 2, sample_count, 21, {0.01})[20],
           normal_cdf(0.0, std::sqrt(kt->variance(0.01))));
}

TEST_CASE("bernoulli: frequency of 1 within 4 standard errors of p", "[random]") {
  for (double p : {0.5, 0.3, 0.01, 0.999}) {
    auto coin = rt::make("bernoulli", {{"p", p}});
    const auto values = rt::draw_values(*coin, 50000, 1.0, 0, 1, stream_id_of(p));
    double ones = 0.0;
    for (double v : values) {
      REQUIRE((v == 0.0 || v == 1.0));
      ones += v;
    }
    const double frequency = ones / static_cast<double>(values.size());
    const double error = std::sqrt(p * (1.0 - p) / static_cast<double>(values.size()));
    std::ostringstream line;
    line << "bernoulli p=" << p << ": frequency " << frequency << " (" << (frequency - p) / error << " SE)";
    rt::report(line.str());
    INFO(line.str());
    CHECK(std::abs(frequency - p) <= 4.0 * error);
  }
}

TEST_CASE("normal quantile: Phi(quantile(p)) = p to a few ulps of its conditioning, tails included", "[random]") {
  using drillsim::random_inputs::normal_lower_quantile;
  using drillsim::random_inputs::normal_quantile;
  // Rounding x alone moves Phi(x) by a relative phi(x) ulp(x) / p ~ x^2 eps in the tails, so the bound
  // allowed is a few ulps of that conditioning: |Phi(x) - p| <= 4 eps (1 + x^2) p.
  const double eps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;  // in units of the allowed bound
  auto check = [&](double p) {
    const double x = normal_lower_quantile(p);
    worst = std::max(worst, std::abs(rt::phi_cdf(x) - p) / (eps * (1.0 + x * x) * p));
  };
  for (double p = 1e-300; p < 0.5; p *= 1.7) check(p);
  for (int i = 1; i < 1000; ++i) check(i / 2000.0);
  rt::report("normal quantile: worst |Phi(x) - p| / (eps (1 + x^2) p) over p in (1e-300, 0.5): " +
             std::to_string(worst));
  CHECK(worst < 4.0);
  // Known values and symmetry.
  CHECK(normal_quantile(0.5) == 0.0);
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-14));
  CHECK(normal_quantile(0.025) == Approx(-1.959963984540054).epsilon(1e-14));
  CHECK(normal_lower_quantile(1e-10) == Approx(-6.361340902404056).epsilon(1e-14));
}
