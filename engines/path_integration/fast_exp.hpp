// exp(x) for x in [-700, 0] without a library call, so the kernel's inner loop vectorises (glibc's exp is a
// call the compiler cannot vectorise without -ffast-math). Relative error below 3e-16. There is no clamp (a
// branch would stop the vectoriser): the kernel only asks for exponents >= -truncation^2 / 2 >= -50.
#pragma once

#include <bit>
#include <cstdint>

namespace drillsim::path_integration {

inline double exp_nonpositive(double x) noexcept {
  // Round x / ln 2 to the nearest integer n with the 1.5 * 2^52 shifter: n ends up in the low mantissa bits.
  constexpr double shifter = 0x1.8p52;
  const double k = x * 1.4426950408889634074 + shifter;
  const double n = k - shifter;
  // Cody-Waite reduction with fdlibm's split of ln 2 (the high part has trailing zeros, so n * hi is exact).
  const double r = (x - n * 6.93147180369123816490e-01) - n * 1.90821492927058770002e-10;  // |r| <= 0.3466
  // Taylor polynomial of e^r to degree 12: remainder 0.3466^13 / 13! < 2e-16.
  double p = 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^n from the integer bits of k: shifting left by 52 keeps only n + 1023 in the exponent field.
  const std::uint64_t bits = (std::bit_cast<std::uint64_t>(k) + 1023u) << 52;
  return p * std::bit_cast<double>(bits);
}

}  // namespace drillsim::path_integration
