// Sample mean and variance of every random input against its exact mean(dt) and variance(dt): mean within 4
// standard errors, variance within 4 standard errors (the latter from the sample fourth moment).
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "random/random_test_support.hpp"

namespace rt = drillsim::test::random;

namespace {

constexpr std::size_t moment_sample_count = 40000;

/// Checks the moments of `values` against the input's exact ones at step length dt.
void check_moments(const std::string& label, const drillsim::RandomInput& input, const std::vector<double>& values,
                   double dt) {
  const rt::SampleStatistics s = rt::statistics(values);
  const double mean = input.mean(dt), variance = input.variance(dt);
  const double mean_error = s.mean_error(variance), variance_error = s.variance_error();
  std::ostringstream line;
  line.precision(6);
  line << label << ": mean " << s.mean << " (exact " << mean << ", " << (s.mean - mean) / mean_error
       << " SE), variance " << s.variance << " (exact " << variance << ", " << (s.variance - variance) / variance_error
       << " SE), n = " << s.n;
  rt::report(line.str());
  INFO(line.str());
  CHECK(std::abs(s.mean - mean) <= 4.0 * mean_error);
  CHECK(std::abs(s.variance - variance) <= 4.0 * variance_error);
}

}  // namespace

TEST_CASE("white_noise: mean and variance 2 pi S0 / dt (eq 3.17)", "[random]") {
  // The seed's chapter 3 intensity S0 = 15 at its step dt = 2e-4 s.
  auto noise = rt::make("white_noise", {{"S0", 15.0}, {"mean", 2.0}, {"unit", std::string("N m")}});
  CHECK(noise->is_process());
  CHECK(noise->state_size() == 0);
  CHECK(std::string(noise->unit()) == "N m");
  for (double dt : {2e-4, 1e-2}) {
    CHECK(noise->variance(dt) == Approx(2.0 * rt::pi * 15.0 / dt).epsilon(1e-15));
    check_moments("white_noise dt=" + std::to_string(dt), *noise, rt::draw_values(*noise, moment_sample_count, dt, 3),
                  dt);
  }
}

TEST_CASE("gaussian: plain and truncated moments", "[random]") {
  struct Case {
    std::string label;
    std::map<std::string, drillsim::Value> parameters;
  };
  const std::vector<Case> cases = {
      {"plain N(0.3, 0.05^2)", {{"mean", 0.3}, {"std", 0.05}}},
      {"truncated [0.25, 0.4]", {{"mean", 0.3}, {"std", 0.05}, {"lower", 0.25}, {"upper", 0.4}}},
      {"half-normal lower = mean", {{"mean", 0.3}, {"std", 0.05}, {"lower", 0.3}}},
      {"upper only at mean - std", {{"mean", 0.3}, {"std", 0.05}, {"upper", 0.25}}},
      {"far tail [mean + 3 std, mean + 4 std]", {{"mean", 0.3}, {"std", 0.05}, {"lower", 0.45}, {"upper", 0.5}}},
      {"far lower tail z < -6", {{"mean", 0.0}, {"std", 1.0}, {"upper", -6.0}}},
  };
  for (const Case& c : cases) {
    auto law = rt::make("gaussian", c.parameters);
    CHECK_FALSE(law->is_process());
    check_moments("gaussian " + c.label, *law, rt::draw_values(*law, moment_sample_count), 1.0);
  }
}

TEST_CASE("gaussian: truncated moments agree with numerical integration of the density", "[random]") {
  // Independent of the closed forms: Simpson's rule on the truncated density over [lower, upper].
  struct Case {
    double mean, std, lower, upper;
  };
  for (const Case c :
       {Case{0.3, 0.05, 0.25, 0.4}, Case{0.3, 0.05, 0.45, 0.5}, Case{0.0, 1.0, -0.5, 2.5}, Case{0.0, 1.0, 6.0, 7.0}}) {
    auto law = rt::make("gaussian", {{"mean", c.mean}, {"std", c.std}, {"lower", c.lower}, {"upper", c.upper}});
    const int intervals = 20000;
    const double h = (c.upper - c.lower) / intervals;
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    for (int i = 0; i <= intervals; ++i) {
      const double x = c.lower + i * h;
      const double w = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      const double z = (x - c.mean) / c.std;
      const double density = std::exp(-0.5 * z * z);
      m0 += w * density;
      m1 += w * density * x;
      m2 += w * density * x * x;
    }
    const double mean = m1 / m0, variance = m2 / m0 - mean * mean;
    INFO("mean " << c.mean << " std " << c.std << " [" << c.lower << ", " << c.upper << "]");
    CHECK(law->mean(1.0) == Approx(mean).epsilon(1e-10));
    CHECK(law->variance(1.0) == Approx(variance).epsilon(1e-8));
  }
}

TEST_CASE("gaussian: std = 0 gives the constant mean", "[random]") {
  auto law = rt::make("gaussian", {{"mean", 0.25}, {"std", 0.0}, {"lower", 0.0}, {"upper", 1.0}});
  CHECK(law->mean(1.0) == 0.25);
  CHECK(law->variance(1.0) == 0.0);
  for (double v : rt::draw_values(*law, 1000)) REQUIRE(v == 0.25);
}

TEST_CASE("bernoulli: mean p, variance p (1 - p)", "[random]") {
  for (double p : {0.3, 0.02}) {
    auto coin = rt::make("bernoulli", {{"p", p}});
    check_moments("bernoulli p=" + std::to_string(p), *coin, rt::draw_values(*coin, moment_sample_count), 1.0);
  }
  for (double p : {0.0, 1.0}) {
    auto coin = rt::make("bernoulli", {{"p", p}});
    CHECK(coin->variance(1.0) == 0.0);
    for (double v : rt::draw_values(*coin, 5000)) REQUIRE(v == p);
  }
}

TEST_CASE("uniform: mean (a + b) / 2, variance (b - a)^2 / 12", "[random]") {
  auto law = rt::make("uniform", {{"lower", 0.2}, {"upper", 0.5}});
  CHECK(law->mean(1.0) == Approx(0.35).epsilon(1e-15));
  CHECK(law->variance(1.0) == Approx(0.09 / 12.0).epsilon(1e-14));
  check_moments("uniform [0.2, 0.5]", *law, rt::draw_values(*law, moment_sample_count), 1.0);
}

TEST_CASE("lognormal: the given mean and std are the variable's own", "[random]") {
  for (double std : {0.1, 0.6}) {
    auto law = rt::make("lognormal", {{"mean", 0.3}, {"std", std}});
    CHECK(law->mean(1.0) == 0.3);
    CHECK(law->variance(1.0) == std * std);
    check_moments("lognormal mean 0.3 std " + std::to_string(std), *law, rt::draw_values(*law, moment_sample_count),
                  1.0);
  }
}

TEST_CASE("ornstein_uhlenbeck: stationary moments at every step", "[random]") {
  auto ou = rt::make("ornstein_uhlenbeck", {{"mean", 0.3}, {"std", 0.05}, {"correlation_time", 2.0}});
  CHECK(ou->state_size() == 1);
  const auto paths = rt::draw_paths(*ou, 11, 3, moment_sample_count, 41, {0.6});
  check_moments("ornstein_uhlenbeck step 0", *ou, paths[0], 0.6);
  check_moments("ornstein_uhlenbeck step 40", *ou, paths[40], 0.6);
}

TEST_CASE("kanai_tajimi: stationary moments at every step", "[random]") {
  // Kanai and Tajimi's firm-ground values omega_g = 15.6 rad/s, zeta_g = 0.6.
  auto kt = rt::make("kanai_tajimi", {{"S0", 0.5}, {"omega_g", 15.6}, {"zeta_g", 0.6}, {"mean", 1.0}});
  CHECK(kt->state_size() == 2);
  CHECK(kt->variance(0.01) == Approx(rt::pi * 0.5 * 15.6 * (1.0 + 4.0 * 0.36) / 1.2).epsilon(1e-14));
  const auto paths = rt::draw_paths(*kt, 12, 4, moment_sample_count, 41, {0.01});
  check_moments("kanai_tajimi step 0", *kt, paths[0], 0.01);
  check_moments("kanai_tajimi step 40", *kt, paths[40], 0.01);
}
