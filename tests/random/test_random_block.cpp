// The vectorised normals (drillsim/random_block.hpp) against an independent scalar evaluation of the same
// definition (Random123's own Philox4x32-10, std::log, std::sqrt, std::cos, std::sin), bit-identical across the
// instruction-set levels and block layouts, and standard normal by their moments.
#include <Random123/philox.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/random_block.hpp>
#include <vector>

namespace {

using drillsim::SimdLevel;

/// The generator's definition, evaluated one sample at a time with the C library's functions.
double reference_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t sample, std::uint64_t step,
                        std::uint64_t draw) {
  r123::Philox4x64 derive;
  const std::uint64_t word = derive({{draw, 0, 0, 0x6b65792d626c6f63ULL}}, {{seed, stream}})[0];
  r123::Philox4x32 philox;
  const std::uint64_t group = sample / 2;
  const r123::Philox4x32::ctr_type counter = {
      {static_cast<std::uint32_t>(group), static_cast<std::uint32_t>(group >> 32), static_cast<std::uint32_t>(step),
       static_cast<std::uint32_t>(step >> 32)}};
  const r123::Philox4x32::key_type key = {{static_cast<std::uint32_t>(word), static_cast<std::uint32_t>(word >> 32)}};
  const auto r = philox(counter, key);
  const double u1 = drillsim::open_unit((std::uint64_t{r[0]} << 32) | r[1]);
  const double u2 = drillsim::open_unit((std::uint64_t{r[2]} << 32) | r[3]);
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 6.283185307179586476925286766559 * u2;
  return sample % 2 == 0 ? radius * std::cos(angle) : radius * std::sin(angle);
}

std::vector<SimdLevel> supported_levels() {
  std::vector<SimdLevel> levels;
  for (const SimdLevel level : {SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512}) {
    if (drillsim::simd_level_supported(level))
      levels.push_back(level);
    else
      WARN("this CPU has no " << drillsim::simd_level_name(level) << ": that level is not compared here");
  }
  return levels;
}

}  // namespace

TEST_CASE("random_block: the definition, evaluated independently with the C library", "[random]") {
  // Our ln and sin/cos are within 1 ulp and the angle's reduction is exact (the library's 2 pi u rounds once
  // more): |z| < 7 here, so a few 1e-15 of absolute difference is all that rounding allows.
  for (const SimdLevel level : supported_levels()) {
    std::vector<double> values(4099);
    drillsim::fill_standard_normals(level, {2024, 77, 3, 123456789012ULL}, values.size(), values.data(), 2);
    double worst = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double expected = reference_normal(2024, 77, 3 + i, 123456789012ULL, 2);
      worst = std::max(worst, std::abs(values[i] - expected) / (1.0 + std::abs(expected)));
    }
    INFO(drillsim::simd_level_name(level));
    CHECK(worst < 5e-15);
  }
}

TEST_CASE("random_block: bit-identical for every instruction-set level and block layout", "[random]") {
  const std::size_t n = 1001;
  std::vector<double> whole(n);
  drillsim::fill_standard_normals(SimdLevel::sse2, {9, 4, 10, 77}, n, whole.data());
  for (const SimdLevel level : supported_levels()) {
    INFO(drillsim::simd_level_name(level));
    std::vector<double> same(n);
    drillsim::fill_standard_normals(level, {9, 4, 10, 77}, n, same.data());
    for (std::size_t i = 0; i < n; ++i) REQUIRE(same[i] == whole[i]);
    // Blocks of every length from 1 to 19, starting at odd and even samples.
    for (std::size_t block = 1; block < 20; ++block) {
      std::vector<double> pieces(n);
      for (std::size_t begin = 0; begin < n; begin += block) {
        const std::size_t count = std::min(block, n - begin);
        drillsim::fill_standard_normals(level, {9, 4, 10 + begin, 77}, count, pieces.data() + begin);
      }
      for (std::size_t i = 0; i < n; ++i) REQUIRE(pieces[i] == whole[i]);
    }
  }
  // The active level (DRILLSIM_ISA or the CPU's best) gives the same bits too.
  std::vector<double> active(n);
  drillsim::fill_standard_normals({9, 4, 10, 77}, n, active.data());
  for (std::size_t i = 0; i < n; ++i) REQUIRE(active[i] == whole[i]);
  // Another seed, stream, step or draw gives other values.
  std::vector<double> other(n);
  for (const drillsim::VariateKey key :
       {drillsim::VariateKey{10, 4, 10, 77}, drillsim::VariateKey{9, 5, 10, 77}, drillsim::VariateKey{9, 4, 10, 78}}) {
    drillsim::fill_standard_normals(key, n, other.data());
    std::size_t equal = 0;
    for (std::size_t i = 0; i < n; ++i) equal += other[i] == whole[i] ? 1 : 0;
    CHECK(equal == 0);
  }
  drillsim::fill_standard_normals({9, 4, 10, 77}, n, other.data(), 1);
  std::size_t equal = 0;
  for (std::size_t i = 0; i < n; ++i) equal += other[i] == whole[i] ? 1 : 0;
  CHECK(equal == 0);
}

TEST_CASE("random_block: moments of a standard normal, and neighbouring samples uncorrelated", "[random]") {
  // n = 2^21 values over 64 steps: the standard errors of the mean, variance, third and fourth moments are
  // sqrt(1/n), sqrt(2/n), sqrt(15/n), sqrt(96/n) (moments of N(0, 1)); bounds at 5 standard errors. The pair
  // (2g, 2g+1) shares its radius: their correlation, and that of their squares (sd sqrt(1/m) and, for the
  // squares' correlation, about sqrt(1/m)), must vanish.
  const std::size_t samples = 32768, steps = 64;
  const double n = static_cast<double>(samples * steps);
  std::vector<double> z(samples);
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0, pair = 0.0, pair_squares = 0.0;
  for (std::uint64_t step = 0; step < steps; ++step) {
    drillsim::fill_standard_normals({31, 8, 0, step}, samples, z.data());
    for (std::size_t i = 0; i < samples; ++i) {
      const double x = z[i], x2 = x * x;
      m1 += x;
      m2 += x2;
      m3 += x2 * x;
      m4 += x2 * x2;
    }
    for (std::size_t i = 0; i + 1 < samples; i += 2) {
      pair += z[i] * z[i + 1];
      pair_squares += (z[i] * z[i] - 1.0) * (z[i + 1] * z[i + 1] - 1.0);
    }
  }
  const double pairs = n / 2.0;
  CHECK(std::abs(m1 / n) < 5.0 * std::sqrt(1.0 / n));
  CHECK(std::abs(m2 / n - 1.0) < 5.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(m3 / n) < 5.0 * std::sqrt(15.0 / n));
  CHECK(std::abs(m4 / n - 3.0) < 5.0 * std::sqrt(96.0 / n));
  CHECK(std::abs(pair / pairs) < 5.0 * std::sqrt(1.0 / pairs));
  // E[(x^2-1)(y^2-1)] = 0 for independent normals; its variance is Var(x^2)^2 = 4.
  CHECK(std::abs(pair_squares / pairs) < 5.0 * std::sqrt(4.0 / pairs));
}
