// Standard normal CDF, density and quantile, accurate in both tails, and the normal law truncated to an
// interval sampled by inverting its CDF (one uniform in, one value out: no rejection loop, so every random
// key maps to exactly one value whatever the block layout).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace drillsim::random_inputs {

inline constexpr double inv_sqrt_two = 0.70710678118654752440084436210485;
inline constexpr double inv_sqrt_two_pi = 0.39894228040143267793994605993438;
inline constexpr double sqrt_two_pi = 2.5066282746310005024157652848110;

/// Phi(z) = P(Z <= z); erfc keeps full relative precision in the lower tail.
inline double normal_cdf(double z) noexcept { return 0.5 * std::erfc(-z * inv_sqrt_two); }
/// 1 - Phi(z), without cancellation in the upper tail.
inline double normal_upper_tail(double z) noexcept { return 0.5 * std::erfc(z * inv_sqrt_two); }
inline double normal_pdf(double z) noexcept { return inv_sqrt_two_pi * std::exp(-0.5 * z * z); }

/// x with Phi(x) = p for 0 < p < 0.97575 (used for p <= 0.5, where p carries full relative precision).
/// Acklam's rational approximation (relative error below 1.15e-9), then one Halley step on Phi(x) - p with the
/// erfc-based CDF, which lands within a few ulps.
inline double normal_lower_quantile(double p) noexcept {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // exp(x^2 / 2) overflows only beyond |x| ~ 37.6 (p < 1e-308), where the approximation alone is kept.
  if (0.5 * x * x < 700.0) {
    const double e = normal_cdf(x) - p;
    const double u = e * sqrt_two_pi * std::exp(0.5 * x * x);
    x -= u / (1.0 + 0.5 * x * u);
  }
  return x;
}

/// x with Phi(x) = p, 0 < p < 1 (for p > 1/2 the precision is that of 1 - p, as for any quantile of p).
inline double normal_quantile(double p) noexcept {
  return p > 0.5 ? -normal_lower_quantile(1.0 - p) : normal_lower_quantile(p);
}

/// The standard normal law restricted to [a, b] (a < b, either may be infinite).
class TruncatedStandardNormal {
 public:
  TruncatedStandardNormal(double a, double b) noexcept
      : a_(a), b_(b), below_(normal_cdf(a)), above_(normal_upper_tail(b)) {
    // The probability inside, from whichever tails avoid subtracting numbers close to 1.
    if (a >= 0.0)
      mass_ = normal_upper_tail(a) - above_;
    else if (b <= 0.0)
      mass_ = normal_cdf(b) - below_;
    else
      mass_ = (1.0 - below_) - above_;
  }

  [[nodiscard]] double a() const noexcept { return a_; }
  [[nodiscard]] double b() const noexcept { return b_; }
  /// Phi(b) - Phi(a).
  [[nodiscard]] double mass() const noexcept { return mass_; }

  /// CDF inversion: the value whose truncated CDF equals u in (0, 1]. The cumulative probability is built
  /// from the nearer tail (Phi(a) + u mass below the median, Q(b) + (1 - u) mass above it), so both tails
  /// keep full relative precision and a far-tail interval such as [8, 9] is sampled as accurately as [-1, 1].
  [[nodiscard]] double sample(double u) const noexcept {
    // open_unit can round to exactly 1; keep u < 1 so that an infinite upper bound is never returned.
    u = std::min(u, 1.0 - 0x1.0p-53);
    const double below = below_ + u * mass_;
    const double z = below <= 0.5 ? normal_lower_quantile(below) : -normal_lower_quantile(above_ + (1.0 - u) * mass_);
    return std::clamp(z, a_, b_);  // rounding must not leave the interval
  }

  /// E[Z | a <= Z <= b] = (phi(a) - phi(b)) / mass.
  [[nodiscard]] double mean() const noexcept { return (normal_pdf(a_) - normal_pdf(b_)) / mass_; }
  /// Var[Z | a <= Z <= b] = 1 + (a phi(a) - b phi(b)) / mass - mean^2.
  [[nodiscard]] double variance() const noexcept {
    const double m = mean();
    return 1.0 + (z_pdf(a_) - z_pdf(b_)) / mass_ - m * m;
  }

 private:
  static double z_pdf(double z) noexcept { return std::isinf(z) ? 0.0 : z * normal_pdf(z); }

  double a_, b_, below_, above_, mass_ = 0.0;
};

}  // namespace drillsim::random_inputs
