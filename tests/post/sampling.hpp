// Random samples and confidence bounds for the statistics tests (draws only through drillsim/random.hpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <drillsim/random.hpp>
#include <vector>

namespace drillsim::test {

/// n standard normal variates; `stream` separates independent data sets of one test.
inline std::vector<double> normal_samples(std::size_t n, std::uint64_t stream, std::uint64_t seed = 20240611) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; i += 4) {
    const auto z = standard_normals({seed, stream, i / 4, 0});
    for (std::size_t k = 0; k < 4 && i + k < n; ++k) x[i + k] = z[k];
  }
  return x;
}

/// n exponential variates of unit mean (skewness 2, kurtosis 9: far from normal).
inline std::vector<double> exponential_samples(std::size_t n, std::uint64_t stream, std::uint64_t seed = 20240611) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; i += 4) {
    const auto u = uniforms({seed, stream, i / 4, 0});
    for (std::size_t k = 0; k < 4 && i + k < n; ++k) x[i + k] = -std::log(u[k]);
  }
  return x;
}

/// Standard normal cumulative distribution.
inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// Quantile of the chi-square distribution with `dof` degrees of freedom at the standard normal quantile z
/// (Wilson-Hilferty; relative error below 1e-3 for dof >= 30, the sizes used here).
inline double chi_square_quantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + z * std::sqrt(a);
  return dof * c * c * c;
}

/// z of a two-sided test at alpha = 1e-3.
inline constexpr double z_two_sided_1e3 = 3.2905267314919;

}  // namespace drillsim::test
