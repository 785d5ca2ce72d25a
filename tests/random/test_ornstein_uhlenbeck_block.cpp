// ornstein_uhlenbeck with generator = "block": every value is the exact transition driven by the block normals of
// drillsim/random_block.hpp (recomputed here step by step from fill_standard_normals), the same for any block
// layout, and its lag-k autocorrelation is exp(-k dt / tau) (standard error (1 - rho^2) / sqrt(n), bound 4 SE).
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/random_block.hpp>
#include <sstream>

#include "random/random_test_support.hpp"

namespace rt = drillsim::test::random;

TEST_CASE("ornstein_uhlenbeck block generator: the exact transition of the block normals", "[random]") {
  const double mean = 0.3, std_dev = 0.05, tau = 2.0, dt = 0.6;
  auto ou =
      rt::make("ornstein_uhlenbeck",
               {{"mean", mean}, {"std", std_dev}, {"correlation_time", tau}, {"generator", std::string("block")}});
  const std::size_t samples = 1003, steps = 6;
  const auto whole = rt::draw_paths(*ou, 21, 9, samples, steps, {dt});
  // The recurrence of the header comment, written out here: x_0 = m + std U_0,
  // x_{k+1} = m + (x_k - m) exp(-dt / tau) + std sqrt(1 - exp(-2 dt / tau)) U_{k+1}.
  const double decay = std::exp(-dt / tau), innovation = std_dev * std::sqrt(1.0 - std::exp(-2.0 * dt / tau));
  std::vector<double> normals(samples), x(samples);
  double worst = 0.0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    drillsim::fill_standard_normals({21, 9, 0, k}, samples, normals.data());
    for (std::size_t i = 0; i < samples; ++i) {
      x[i] = k == 0 ? mean + std_dev * normals[i] : mean + (x[i] - mean) * decay + innovation * normals[i];
      worst = std::max(worst, std::abs(whole[k][i] - x[i]));
    }
  }
  // Only the rounding of sqrt(1 - e) against the plugin's sqrt(-expm1) differs: a few ulps of 0.3.
  CHECK(worst < 1e-15);
  // Any block layout gives the same bits (blocks of 7 and 64 samples against one of 4096).
  for (const std::size_t block : {std::size_t{7}, std::size_t{64}}) {
    const auto pieces = rt::draw_paths(*ou, 21, 9, samples, steps, {dt}, block);
    for (std::size_t k = 0; k < steps; ++k)
      for (std::size_t i = 0; i < samples; ++i) REQUIRE(pieces[k][i] == whole[k][i]);
  }
  // And other values than the scalar generator's (same keys, other normals).
  auto scalar = rt::make("ornstein_uhlenbeck", {{"mean", mean}, {"std", std_dev}, {"correlation_time", tau}});
  const auto other = rt::draw_paths(*scalar, 21, 9, samples, 1, {dt});
  std::size_t equal = 0;
  for (std::size_t i = 0; i < samples; ++i) equal += other[0][i] == whole[0][i] ? 1 : 0;
  CHECK(equal == 0);
}

TEST_CASE("ornstein_uhlenbeck block generator: lag-k autocorrelation exp(-k dt / tau)", "[random]") {
  const double tau = 2.0, dt = 0.6;
  auto ou = rt::make("ornstein_uhlenbeck",
                     {{"mean", 0.3}, {"std", 0.05}, {"correlation_time", tau}, {"generator", std::string("block")}});
  const std::size_t paths = 20000;
  const auto values = rt::draw_paths(*ou, 24, 9, paths, 6, {dt});
  for (int k = 1; k <= 5; ++k) {
    const double exact = std::exp(-k * dt / tau);
    const double r = rt::correlation(values[0], values[k]);
    const double error = (1.0 - exact * exact) / std::sqrt(static_cast<double>(paths));
    std::ostringstream line;
    line << "ornstein_uhlenbeck block lag " << k << ": r = " << r << " (exact " << exact << ", " << (r - exact) / error
         << " SE)";
    rt::report(line.str());
    INFO(line.str());
    CHECK(std::abs(r - exact) <= 4.0 * error);
  }
}

TEST_CASE("ornstein_uhlenbeck: an unknown generator is refused", "[random]") {
  CHECK_THROWS_WITH(
      rt::make("ornstein_uhlenbeck", {{"std", 0.05}, {"correlation_time", 2.0}, {"generator", std::string("blocks")}}),
      Catch::Contains("generator") && Catch::Contains("blocks"));
}

TEST_CASE("ornstein_uhlenbeck block generator: a correlation length far below the step is the block gaussian",
          "[random]") {
  // dt / tau = 3e4: exp(-dt / tau) is 0 and sqrt(-expm1(-2 dt / tau)) is 1 in double, so every value is
  // m + std U with the block normals, the same bits as gaussian with generator = "block" at the same keys (the
  // ch6 "length -> 0 equals strategy 1" comparison, for the block generators).
  auto field =
      rt::make("ornstein_uhlenbeck",
               {{"mean", 0.22}, {"std", 0.02}, {"correlation_time", 1e-3}, {"generator", std::string("block")}});
  auto iid = rt::make("gaussian", {{"mean", 0.22}, {"std", 0.02}, {"generator", std::string("block")}});
  const auto along = rt::draw_paths(*field, 25, 3, 515, 4, {30.0});
  const auto independent = rt::draw_paths(*iid, 25, 3, 515, 4, {30.0});
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < 515; ++i) REQUIRE(along[k][i] == independent[k][i]);
}
