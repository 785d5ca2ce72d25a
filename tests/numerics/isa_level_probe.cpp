// Prints the instruction-set level this process runs at (drillsim/random_block.hpp's active_simd_level(), which
// DRILLSIM_ISA forces) and a 64-bit FNV-1a hash of the bits of every vectorised kernel's output on fixed inputs:
// the block normals, and the banded product, solve and combined right-hand side (drillsim/banded.hpp) for band
// widths 0-3 (the unrolled paths) and 5 (the general path), at block sizes that leave a partial vector (13) and
// that fill whole ones (64). isa_levels.sh runs it once per level and compares the hashes.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <drillsim/banded.hpp>
#include <drillsim/random_block.hpp>
#include <vector>

namespace {

std::uint64_t hash_bits(const std::vector<double>& values) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const double v : values) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xff;
      hash *= 0x100000001b3ULL;
    }
  }
  return hash;
}

/// Values in [-1, 1) from a 64-bit LCG (Knuth's MMIX constants), so the inputs are the same in every process.
std::vector<double> inputs(std::size_t n, std::uint64_t seed) {
  std::vector<double> v(n);
  std::uint64_t state = seed;
  for (double& x : v) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    x = static_cast<double>(state >> 11) * 0x1.0p-52 - 1.0;
  }
  return v;
}

/// A dense column-major symmetric positive definite n x n matrix with half-bandwidth p (diagonally dominant).
std::vector<double> spd_band(std::size_t n, std::size_t p, std::uint64_t seed) {
  std::vector<double> dense(n * n, 0.0);
  const std::vector<double> r = inputs(n * (p + 1), seed);
  for (std::size_t i = 0; i < n; ++i) {
    dense[i * n + i] = 2.0 * static_cast<double>(p) + 1.5 + r[i * (p + 1)];
    for (std::size_t k = 1; k <= p && i + k < n; ++k)
      dense[i * n + i + k] = dense[(i + k) * n + i] = r[i * (p + 1) + k];
  }
  return dense;
}

void report(const char* what, std::size_t p, std::size_t count, const std::vector<double>& values) {
  std::printf("%s p=%zu count=%zu %016llx\n", what, p, count, static_cast<unsigned long long>(hash_bits(values)));
}

}  // namespace

int main() {
  std::printf("level %s\n", drillsim::simd_level_name(drillsim::active_simd_level()));
  for (const std::size_t count : {std::size_t{13}, std::size_t{64}}) {
    std::vector<double> normals(count * 37);
    drillsim::fill_standard_normals({2026, 15, 3, 1234567}, normals.size(), normals.data(), 1);
    report("normals", 0, count, normals);
  }
  const std::size_t n = 23;
  for (const std::size_t p : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{5}}) {
    const std::vector<double> dense_a = spd_band(n, p, 11 + p), dense_b = spd_band(n, p, 29 + p);
    const std::vector<double> dense_k = spd_band(n, p, 47 + p);
    const drillsim::banded::BandMatrix a(dense_a.data(), n, p), b(dense_b.data(), n, p);
    const drillsim::banded::SymmetricBandFactor factor(dense_k.data(), n, p);
    const std::vector<double> load = inputs(n, 5);
    for (const std::size_t count : {std::size_t{13}, std::size_t{64}}) {
      const std::vector<double> y = inputs(n * count, 101 + count), z = inputs(n * count, 202 + count);
      std::vector<double> product(n * count);
      a.multiply(y.data(), product.data(), count);
      report("multiply", p, count, product);
      std::vector<double> solved = y;
      factor.solve(solved.data(), count);
      report("solve", p, count, solved);
      for (const double* f : {load.data(), static_cast<const double*>(nullptr)}) {
        std::vector<double> x(n * count);
        drillsim::banded::combine_forward(a, y.data(), b, z.data(), f, factor, x.data(), count);
        factor.backward(x.data(), count);
        report(f != nullptr ? "combine_forward+backward(load)" : "combine_forward+backward", p, count, x);
      }
    }
  }
  return 0;
}
