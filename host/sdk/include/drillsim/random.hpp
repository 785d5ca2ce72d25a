// Counter-based random numbers (Random123 Philox4x64-10).
//
// Every variate is a pure function of (seed, stream, sample, step, draw): no generator state is carried
// between samples or threads, so results are bit-identical for any thread count, block size or MPI layout.
// `stream` identifies one random input of a study (the host derives it from the input's role name).
#pragma once

#include <Random123/philox.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace drillsim {

struct VariateKey {
  std::uint64_t seed = 0;
  std::uint64_t stream = 0;
  std::uint64_t sample = 0;
  std::uint64_t step = 0;
};

/// Four independent 64-bit words for `key`; `draw` selects further words at the same (sample, step).
inline std::array<std::uint64_t, 4> random_words(const VariateKey& key, std::uint64_t draw = 0) noexcept {
  r123::Philox4x64 generator;
  const r123::Philox4x64::key_type k = {{key.seed, key.stream}};
  const r123::Philox4x64::ctr_type c = {{key.sample, key.step, draw, 0x6472696c6c73696dULL}};
  const r123::Philox4x64::ctr_type r = generator(c, k);
  return {r[0], r[1], r[2], r[3]};
}

/// Uniform on the open interval (0, 1): never 0 (log() is safe) and never 1. 52 bits plus a half keep every
/// value exactly representable: (2^52 - 0.5) 2^-52 = 1 - 2^-53 < 1, whereas 53 bits would round the top
/// value up to 1.0.
inline double open_unit(std::uint64_t word) noexcept { return (static_cast<double>(word >> 12) + 0.5) * 0x1.0p-52; }

inline std::array<double, 4> uniforms(const VariateKey& key, std::uint64_t draw = 0) noexcept {
  const auto w = random_words(key, draw);
  return {open_unit(w[0]), open_unit(w[1]), open_unit(w[2]), open_unit(w[3])};
}

/// Four standard normal variates by the Box-Muller transform (no rejection, so every key maps to fixed
/// values: reproducibility does not depend on how many draws a rejection loop happened to need).
inline std::array<double, 4> standard_normals(const VariateKey& key, std::uint64_t draw = 0) noexcept {
  const auto u = uniforms(key, draw);
  constexpr double two_pi = 6.283185307179586476925286766559;
  const double r0 = std::sqrt(-2.0 * std::log(u[0]));
  const double r1 = std::sqrt(-2.0 * std::log(u[2]));
  return {r0 * std::cos(two_pi * u[1]), r0 * std::sin(two_pi * u[1]), r1 * std::cos(two_pi * u[3]),
          r1 * std::sin(two_pi * u[3])};
}

/// The first of standard_normals(key, draw), bit for bit, at a third of the cost: inputs that need one
/// normal per (sample, step) skip the three they would throw away.
inline double standard_normal(const VariateKey& key, std::uint64_t draw = 0) noexcept {
  const auto u = uniforms(key, draw);
  constexpr double two_pi = 6.283185307179586476925286766559;
  return std::sqrt(-2.0 * std::log(u[0])) * std::cos(two_pi * u[1]);
}

/// Standard normals for the samples [first.sample, first.sample + count) at one (seed, stream, step), written
/// to out[0..count): sample s takes lane s mod 4 of standard_normals({seed, stream, s / 4, step}, draw), so one
/// Philox call and two Box-Muller pairs serve four neighbouring samples (a third of standard_normal's cost
/// per value). Each value depends on its sample index only, never on where a block of samples starts or ends.
inline void standard_normals_across_samples(const VariateKey& first, std::size_t count, double* out,
                                            std::uint64_t draw = 0) noexcept {
  const std::uint64_t end = first.sample + count;
  for (std::uint64_t s = first.sample; s < end;) {
    const std::uint64_t group = s / 4;
    const auto z = standard_normals({first.seed, first.stream, group, first.step}, draw);
    const std::uint64_t group_end = std::min(end, 4 * group + 4);
    for (; s < group_end; ++s) *out++ = z[s % 4];
  }
}

/// Stable 64-bit stream id of a name (FNV-1a), so adding an input never renumbers the others.
constexpr std::uint64_t stream_id(const char* name) noexcept {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (; *name != '\0'; ++name) {
    hash ^= static_cast<unsigned char>(*name);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace drillsim
