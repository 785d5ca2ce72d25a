// The paired standard error of a difference map (host/src/sweep_outputs.cpp, paired_difference_stderr): the cases of
// a [cases] sweep share the seed, so sample i of both shares its random draws; against values computed by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "sweep_outputs.hpp"

using drillsim::host::paired_difference_stderr;

TEST_CASE("paired standard error: the per-sample differences' standard error, by hand", "[control][sweep]") {
  // Indicators of 5 samples: a = 1 0 1 1 0, b = 1 0 0 1 0. d = a - b = 0 0 1 0 0: mean 0.2, s_d^2 = (4 x 0.04 +
  // 0.64) / 4 = 0.2, SE = sqrt(0.2 / 5) = 0.2 exactly. The independent bound is sqrt(0.3 / 5 + 0.3 / 5) = 0.3464:
  // the shared draws make the difference 1.7 times better known than the bound says.
  const std::vector<double> a = {1, 0, 1, 1, 0}, b = {1, 0, 0, 1, 0};
  CHECK(paired_difference_stderr(a, b) == Approx(0.2).epsilon(1e-14));
  // Two cases that agree in every sample: their difference has no error.
  CHECK(paired_difference_stderr(a, a) == 0.0);
}

TEST_CASE("paired standard error: unequal sample counts and undefined samples", "[control][sweep]") {
  // a = 1 2 3 4 (n_a = 4), b = 2 2 4 (n_b = 3, adaptive stopping ran fewer), m = 3 pairs. s_a^2 = 5/3, s_b^2 = 4/3,
  // s_ab over the pairs (1,2), (2,2), (3,4) with means 2 and 8/3: (2/3 + 0 + 4/3) / 2 = 1.
  // Var = (5/3) / 4 + (4/3) / 3 - 2 x 1 x 3 / (4 x 3) = 0.3611111, SE = 0.6009252.
  const std::vector<double> a = {1, 2, 3, 4}, b = {2, 2, 4};
  CHECK(paired_difference_stderr(a, b) == Approx(std::sqrt(5.0 / 12.0 + 4.0 / 9.0 - 0.5)).epsilon(1e-14));
  // A NaN (undefined for that sample) leaves the sample out of its case and of the pairs: the same numbers.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> b_nan = {2, 2, 4, nan};
  CHECK(paired_difference_stderr(a, b_nan) == Approx(std::sqrt(5.0 / 12.0 + 4.0 / 9.0 - 0.5)).epsilon(1e-14));
  // Fewer than two pairs: undefined, never a made-up number.
  CHECK(std::isnan(paired_difference_stderr({1, nan, 3}, {1, 2, nan})));
  CHECK(std::isnan(paired_difference_stderr({1}, {2})));
}
