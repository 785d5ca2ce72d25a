// drillsim::stats: moments, percentiles, density histograms and envelopes against hand values, exact
// distributions and the scatter of independent batches.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/statistics.hpp>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "post/sampling.hpp"

namespace stats = drillsim::stats;
using drillsim::test::chi_square_quantile;
using drillsim::test::normal_cdf;
using drillsim::test::z_two_sided_1e3;

namespace {

constexpr double pi = 3.14159265358979323846;

/// Checks that the observed variance V of B batch statistics agrees with the mean reported squared
/// standard error: dof V / SE^2 must lie inside the two-sided chi-square interval at alpha = 1e-3, with
/// dof = 2 (B - 1) / (2 + g2) for a statistic of excess kurtosis g2 (Satterthwaite; B - 1 for a normally
/// distributed statistic). The sample kurtosis b2 of normal data has g2 = 540 / n to leading order
/// (Pearson 1930), 0.54 at n = 1000: its batch variance scatters more and the interval is wider.
struct SpreadCheck {
  double ratio, low, high;
};

SpreadCheck spread_check(const std::vector<double>& batch_values, double reported_variance,
                         double excess_kurtosis = 0.0) {
  const stats::Moments m = stats::moments(batch_values.data(), batch_values.size());
  const double batches = static_cast<double>(batch_values.size());
  const double dof = 2.0 * (batches - 1.0) / (2.0 + excess_kurtosis);
  const double ratio = dof * m.std * m.std / reported_variance;
  return {ratio, chi_square_quantile(dof, -z_two_sided_1e3), chi_square_quantile(dof, z_two_sided_1e3)};
}

struct BatchStatistics {
  std::vector<double> mean, std, skewness, kurtosis, median, p95;
  double mean_se2 = 0, std_se2 = 0, skewness_se2 = 0, kurtosis_se2 = 0, median_se2 = 0, p95_se2 = 0;
};

template <class Draw>
BatchStatistics run_batches(std::size_t batches, std::size_t n, Draw draw) {
  BatchStatistics b;
  for (std::size_t k = 0; k < batches; ++k) {
    const std::vector<double> x = draw(n, 1000 + k);
    const stats::Moments m = stats::moments(x.data(), n);
    const stats::Percentiles p = stats::percentiles(x.data(), n, {0.5, 0.95});
    b.mean.push_back(m.mean);
    b.std.push_back(m.std);
    b.skewness.push_back(m.skewness);
    b.kurtosis.push_back(m.kurtosis);
    b.median.push_back(p.values[0]);
    b.p95.push_back(p.values[1]);
    b.mean_se2 += m.mean_stderr * m.mean_stderr / static_cast<double>(batches);
    b.std_se2 += m.std_stderr * m.std_stderr / static_cast<double>(batches);
    b.skewness_se2 += m.skewness_stderr * m.skewness_stderr / static_cast<double>(batches);
    b.kurtosis_se2 += m.kurtosis_stderr * m.kurtosis_stderr / static_cast<double>(batches);
    b.median_se2 += p.standard_errors[0] * p.standard_errors[0] / static_cast<double>(batches);
    b.p95_se2 += p.standard_errors[1] * p.standard_errors[1] / static_cast<double>(batches);
  }
  return b;
}

}  // namespace

TEST_CASE("moments of a small data set match hand values", "[post][statistics]") {
  // Deviations from the mean 5: -3 -1 -1 -1 0 0 2 4; sums of powers 2: 32, 3: 42, 4: 356.
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};
  const stats::Moments m = stats::moments(x.data(), x.size());
  CHECK(m.count == 8);
  CHECK(m.mean == 5.0);
  CHECK(m.std == Approx(std::sqrt(32.0 / 7.0)).epsilon(1e-15));
  CHECK(m.skewness == Approx((42.0 / 8.0) / 8.0).epsilon(1e-15));    // m3 / m2^1.5 with m2 = 4
  CHECK(m.kurtosis == Approx((356.0 / 8.0) / 16.0).epsilon(1e-15));  // m4 / m2^2 = 2.78125
  CHECK(m.minimum == 2.0);
  CHECK(m.maximum == 9.0);
  CHECK(m.mean_stderr == Approx(std::sqrt(32.0 / 7.0) / std::sqrt(8.0)).epsilon(1e-15));
  CHECK(m.std_stderr == Approx(std::sqrt((44.5 - 16.0) / (4.0 * 4.0 * 8.0))).epsilon(1e-15));
  const double var_skew = 6.0 * 8 * 7 / (6.0 * 9 * 11);  // 6n(n-1)/((n-2)(n+1)(n+3))
  CHECK(m.skewness_stderr == Approx(std::sqrt(var_skew)).epsilon(1e-15));
  CHECK(m.kurtosis_stderr == Approx(std::sqrt(4.0 * 63 * var_skew / (5.0 * 13))).epsilon(1e-15));
}

TEST_CASE("moments: degenerate data give NaN where undefined, bad data throw", "[post][statistics]") {
  const double one = 3.5;
  const stats::Moments single = stats::moments(&one, 1);
  CHECK(single.mean == 3.5);
  CHECK(std::isnan(single.std));
  CHECK(std::isnan(single.skewness));

  const std::vector<double> constant(10, 2.0);
  const stats::Moments flat = stats::moments(constant.data(), constant.size());
  CHECK(flat.std == 0.0);
  CHECK(flat.std_stderr == 0.0);
  CHECK(std::isnan(flat.skewness));
  CHECK(std::isnan(flat.kurtosis));

  CHECK_THROWS_AS(stats::moments(constant.data(), 0), std::invalid_argument);
  const std::vector<double> bad = {1.0, std::nan(""), 2.0};
  CHECK_THROWS_WITH(stats::moments(bad.data(), bad.size()), Catch::Contains("sample 1 is nan"));
}

TEST_CASE("moments are bit-reproducible and accurate for a large offset", "[post][statistics]") {
  std::vector<double> x = drillsim::test::normal_samples(10000, 7);
  for (double& v : x) v = 1e9 + v;  // a mean far above the spread (e.g. a hook load in N)
  const stats::Moments a = stats::moments(x.data(), x.size());
  const stats::Moments b = stats::moments(x.data(), x.size());
  CHECK(a.mean == b.mean);
  CHECK(a.std == b.std);
  CHECK(a.kurtosis == b.kurtosis);
  // Two-pass: the std of the offset data equals that of the unshifted data to rounding of x itself.
  std::vector<double> y = drillsim::test::normal_samples(10000, 7);
  const stats::Moments c = stats::moments(y.data(), y.size());
  CHECK(a.std == Approx(c.std).epsilon(1e-6));
}

TEST_CASE("moments of 100000 N(0,1) samples are within 4 standard errors", "[post][statistics]") {
  const std::vector<double> x = drillsim::test::normal_samples(100000, 1);
  const stats::Moments m = stats::moments(x.data(), x.size());
  CHECK(std::fabs(m.mean - 0.0) < 4.0 * m.mean_stderr);
  CHECK(std::fabs(m.std - 1.0) < 4.0 * m.std_stderr);
  CHECK(std::fabs(m.skewness - 0.0) < 4.0 * m.skewness_stderr);
  CHECK(std::fabs(m.kurtosis - 3.0) < 4.0 * m.kurtosis_stderr);
  // The standard errors themselves at this n: 1/sqrt(n), 1/sqrt(2n), sqrt(6/n), sqrt(24/n).
  CHECK(m.mean_stderr == Approx(1.0 / std::sqrt(1e5)).epsilon(0.02));
  CHECK(m.std_stderr == Approx(1.0 / std::sqrt(2e5)).epsilon(0.03));
  CHECK(m.skewness_stderr == Approx(std::sqrt(6.0 / 1e5)).epsilon(1e-3));
  CHECK(m.kurtosis_stderr == Approx(std::sqrt(24.0 / 1e5)).epsilon(1e-3));
}

TEST_CASE("standard errors match the scatter of 200 independent normal batches", "[post][statistics]") {
  const BatchStatistics b = run_batches(
      200, 1000, [](std::size_t n, std::uint64_t stream) { return drillsim::test::normal_samples(n, stream); });
  const double kurtosis_of_b2 = 540.0 / 1000.0;
  for (const auto& [what, values, se2, excess] :
       {std::tuple{"mean", &b.mean, b.mean_se2, 0.0}, std::tuple{"std", &b.std, b.std_se2, 0.0},
        std::tuple{"skewness", &b.skewness, b.skewness_se2, 0.0},
        std::tuple{"kurtosis", &b.kurtosis, b.kurtosis_se2, kurtosis_of_b2},
        std::tuple{"median", &b.median, b.median_se2, 0.0}, std::tuple{"p95", &b.p95, b.p95_se2, 0.0}}) {
    const SpreadCheck c = spread_check(*values, se2, excess);
    INFO(what << ": dof * V / SE^2 = " << c.ratio << ", bounds [" << c.low << ", " << c.high << "]");
    CHECK(c.ratio > c.low);
    CHECK(c.ratio < c.high);
  }
}

TEST_CASE("the delta-method std error holds for non-normal data where normal theory fails", "[post][statistics]") {
  const BatchStatistics b = run_batches(
      200, 1000, [](std::size_t n, std::uint64_t stream) { return drillsim::test::exponential_samples(n, stream); });
  const SpreadCheck mean = spread_check(b.mean, b.mean_se2);
  CHECK(mean.ratio > mean.low);
  CHECK(mean.ratio < mean.high);
  const SpreadCheck std = spread_check(b.std, b.std_se2);
  INFO("std: dof * V / SE^2 = " << std.ratio << ", bounds [" << std.low << ", " << std.high << "]");
  CHECK(std.ratio > std.low);
  CHECK(std.ratio < std.high);
  // The normal-theory error sigma / sqrt(2n) is half the true one for exponential data (kurtosis 9):
  // the same check rejects it, so the test can tell the two formulas apart.
  const SpreadCheck normal_theory = spread_check(b.std, 1.0 / (2.0 * 1000));
  CHECK(normal_theory.ratio > normal_theory.high);
}

TEST_CASE("percentiles use type-7 interpolation", "[post][statistics]") {
  std::vector<double> x(101);
  std::iota(x.begin(), x.end(), 0.0);  // 0, 1, ..., 100: the q-th percentile is 100 q
  for (int k = 0; k <= 100; ++k) {
    const double q = k / 100.0;
    CHECK(stats::percentile(x.data(), x.size(), q) == Approx(100.0 * q).margin(1e-12));
  }
  CHECK(stats::percentile(x.data(), x.size(), 0.0) == 0.0);
  CHECK(stats::percentile(x.data(), x.size(), 0.5) == 50.0);
  CHECK(stats::percentile(x.data(), x.size(), 0.25) == 25.0);
  CHECK(stats::percentile(x.data(), x.size(), 1.0) == 100.0);

  const std::vector<double> four = {1, 2, 3, 4};  // h = 3q: q = 0.1 -> 1.3, 0.5 -> 2.5, 0.9 -> 3.7
  CHECK(stats::percentile(four.data(), 4, 0.1) == Approx(1.3).epsilon(1e-15));
  CHECK(stats::percentile(four.data(), 4, 0.5) == 2.5);
  CHECK(stats::percentile(four.data(), 4, 0.9) == Approx(3.7).epsilon(1e-15));

  const std::vector<double> shuffled = {4, 1, 3, 2};
  const stats::Percentiles p = stats::percentiles(shuffled.data(), 4, {0.0, 0.5, 1.0});
  CHECK(p.values == std::vector<double>{1.0, 2.5, 4.0});
  CHECK(std::isnan(p.standard_errors[0]));  // the asymptotic formula does not apply at q = 0 or 1
  CHECK(std::isfinite(p.standard_errors[1]));
  CHECK(std::isnan(p.standard_errors[2]));

  CHECK_THROWS_WITH(stats::percentile(shuffled.data(), 4, 0.5), Catch::Contains("sorted"));
  CHECK_THROWS_WITH(stats::percentile(x.data(), x.size(), 1.5), Catch::Contains("0 <= q <= 1, got 1.5"));
}

TEST_CASE("kernel density of normal data matches the smoothed normal pdf", "[post][statistics]") {
  std::vector<double> x = drillsim::test::normal_samples(20000, 3);
  std::sort(x.begin(), x.end());
  const double h = stats::silverman_bandwidth(x.data(), x.size());
  CHECK(h == Approx(0.9 * std::pow(20000.0, -0.2)).epsilon(0.03));
  // A Gaussian kernel of width h turns N(0,1) into N(0, 1 + h^2) in expectation.
  const double s = std::sqrt(1.0 + h * h);
  for (double at : {-1.5, 0.0, 1.0}) {
    const double expected = std::exp(-0.5 * at * at / (s * s)) / (s * std::sqrt(2.0 * pi));
    // Relative standard deviation of a kernel estimate: sqrt(1 / (2 sqrt(pi) n h f)).
    const double relative_sd = std::sqrt(1.0 / (2.0 * std::sqrt(pi) * 20000.0 * h * expected));
    CHECK(stats::kernel_density(x.data(), x.size(), at, h) == Approx(expected).epsilon(4.0 * relative_sd));
  }
}

TEST_CASE("density histogram of normal samples integrates to 1 and matches the bin probabilities",
          "[post][statistics]") {
  const std::size_t n = 100000;
  const std::vector<double> x = drillsim::test::normal_samples(n, 2);
  const stats::Histogram h = stats::histogram_density(x.data(), n);
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  // Automatic binning: Freedman-Diaconis (about 146 bins here) inside [10, 200], half-bin margins.
  CHECK(h.centres.size() >= 100);
  CHECK(h.centres.size() <= 200);
  CHECK(h.centres.front() == Approx(*lo).margin(1e-12));
  CHECK(h.centres.back() == Approx(*hi).margin(1e-12));
  CHECK(h.outside == 0);

  double integral = 0.0, chi_square = 0.0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < h.centres.size(); ++i) {
    integral += h.density[i] * h.width;
    CHECK(h.density_stderr[i] == Approx(std::sqrt(h.counts[i]) / (n * h.width)).epsilon(1e-14));
    const double a = h.low + i * h.width, b = a + h.width;
    const double p = normal_cdf(b) - normal_cdf(a);
    const double expected_density = p / h.width;
    const double sd = std::sqrt(p * (1.0 - p) / n) / h.width;
    // Per bin: within 4.5 standard deviations (about 150 bins: family-wise alpha below 1e-3).
    CHECK(std::fabs(h.density[i] - expected_density) <= 4.5 * sd + 1e-300);
    if (n * p >= 5.0) {
      chi_square += (h.counts[i] - n * p) * (h.counts[i] - n * p) / (n * p);
      ++used;
    }
  }
  CHECK(integral == Approx(1.0).epsilon(1e-12));
  const double dof = static_cast<double>(used) - 1.0;
  CHECK(chi_square < chi_square_quantile(dof, z_two_sided_1e3));
  CHECK(chi_square > chi_square_quantile(dof, -z_two_sided_1e3));
}

TEST_CASE("density histogram with a given range counts samples outside it", "[post][statistics]") {
  const std::vector<double> x = {-2.0, 0.0, 0.25, 0.5, 0.99, 1.0, 3.0};
  const stats::Histogram h = stats::histogram_density(x.data(), x.size(), 4, 0.0, 1.0);
  CHECK(h.width == 0.25);
  CHECK(h.outside == 2);
  CHECK(h.counts == std::vector<double>{1, 1, 1, 2});  // 1.0 = high belongs to the last bin
  CHECK(h.centres == std::vector<double>{0.125, 0.375, 0.625, 0.875});
  double integral = 0.0;
  for (double d : h.density) integral += d * h.width;
  CHECK(integral == Approx(5.0 / 7.0).epsilon(1e-15));

  CHECK_THROWS_WITH(stats::histogram_density(x.data(), x.size(), 4, 1.0, 0.0), Catch::Contains("low < high"));
  CHECK_THROWS_WITH(stats::histogram_density(x.data(), x.size(), 4, 0.0, stats::not_given),
                    Catch::Contains("both range limits"));
  const std::vector<double> same(5, 7.0);  // constant data still get bins of non-zero width
  const stats::Histogram c = stats::histogram_density(same.data(), same.size());
  CHECK(c.width > 0.0);
  CHECK(c.outside == 0);
}

TEST_CASE("2-D density (seed eq 3.18) integrates to 1 and matches independent normals", "[post][statistics]") {
  const std::size_t n = 200000;
  const std::vector<double> x = drillsim::test::normal_samples(n, 4);
  const std::vector<double> y = drillsim::test::normal_samples(n, 5);
  const stats::Histogram2D automatic = stats::histogram_density_2d(x.data(), y.data(), n);
  double integral = 0.0;
  for (double d : automatic.density) integral += d * automatic.x_axis.width * automatic.y_axis.width;
  CHECK(integral == Approx(1.0).epsilon(1e-12));
  CHECK(automatic.density.size() == automatic.nx * automatic.ny);
  // Summing the joint density over y gives the 1-D density of x on the same bins, exactly.
  for (std::size_t ix = 0; ix < automatic.nx; ++ix) {
    double marginal = 0.0;
    for (std::size_t iy = 0; iy < automatic.ny; ++iy) marginal += automatic.density[iy * automatic.nx + ix];
    CHECK(marginal * automatic.y_axis.width == Approx(automatic.x_axis.density[ix]).epsilon(1e-12));
  }

  // On a fixed 12 x 12 grid over [-3, 3]^2 the cell probability of independent normals is a product of
  // 1-D bin probabilities: a chi-square test over the cells expecting at least 5 samples.
  const stats::Binning grid{12, -3.0, 3.0};
  const stats::Histogram2D h = stats::histogram_density_2d(x.data(), y.data(), n, grid, grid);
  CHECK(h.nx == 12);
  CHECK(h.ny == 12);
  double chi_square = 0.0;
  std::size_t used = 0;
  for (std::size_t iy = 0; iy < 12; ++iy) {
    for (std::size_t ix = 0; ix < 12; ++ix) {
      const double px = normal_cdf(-3.0 + 0.5 * (ix + 1)) - normal_cdf(-3.0 + 0.5 * ix);
      const double py = normal_cdf(-3.0 + 0.5 * (iy + 1)) - normal_cdf(-3.0 + 0.5 * iy);
      const double expected = n * px * py;
      const double count = h.density[iy * 12 + ix] * n * 0.25;
      CHECK(count == Approx(h.counts[iy * 12 + ix]).epsilon(1e-12));
      if (expected >= 5.0) {
        chi_square += (count - expected) * (count - expected) / expected;
        ++used;
      }
    }
  }
  const double dof = static_cast<double>(used) - 1.0;
  CHECK(chi_square < chi_square_quantile(dof, z_two_sided_1e3));
  CHECK(chi_square > chi_square_quantile(dof, -z_two_sided_1e3));
  // P(|x| > 3 or |y| > 3) = 1 - (1 - 2 Phi(-3))^2 = 0.005391; the outside count is binomial.
  const double p_out = 1.0 - std::pow(1.0 - 2.0 * normal_cdf(-3.0), 2);
  CHECK(std::fabs(static_cast<double>(h.outside) - n * p_out) < 4.0 * std::sqrt(n * p_out * (1.0 - p_out)));
}

TEST_CASE("profile envelope of a small samples x points matrix", "[post][statistics]") {
  // 5 samples (rows) x 3 points (columns), sample-major as map_samples returns it.
  const std::vector<double> data = {
      1, 10, -1,  //
      2, 30, -1,  //
      3, 20, -1,  //
      4, 50, -1,  //
      5, 40, -1,  //
  };
  const stats::ProfileEnvelope e = stats::envelope(data.data(), 5, 3);
  CHECK(e.points == 3);
  CHECK(e.mean == std::vector<double>{3, 30, -1});
  CHECK(e.minimum == std::vector<double>{1, 10, -1});
  CHECK(e.maximum == std::vector<double>{5, 50, -1});
  CHECK(e.p50 == std::vector<double>{3, 30, -1});
  // h = 4 q: P5 at h = 0.2, P95 at h = 3.8 (type 7).
  CHECK(e.p5[0] == Approx(1.2).epsilon(1e-15));
  CHECK(e.p5[1] == Approx(12.0).epsilon(1e-15));
  CHECK(e.p95[0] == Approx(4.8).epsilon(1e-15));
  CHECK(e.p95[1] == Approx(48.0).epsilon(1e-15));
  CHECK(e.p5[2] == -1.0);
}
