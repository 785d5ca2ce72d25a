// Runtime instruction-set dispatch of the vectorised normals (drillsim/random_block.hpp). The kernel
// (random_block_kernel.inc) is compiled three times in this file, once per level (drillsim/isa_copies.inc), so one
// binary runs on any x86-64 and uses AVX2 or AVX-512F where the CPU has them. This file is compiled with
// -ffp-contract=off (drillsim_isa_copies in host/CMakeLists.txt): AVX-512F brings FMA instructions, and a fused
// multiply-add would change the AVX-512 path's bits.
#include <Random123/philox.h>
#include <immintrin.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <drillsim/random_block.hpp>

namespace drillsim {

#define DRILLSIM_ISA_KERNELS "random_block_kernel.inc"
#include <drillsim/isa_copies.inc>

namespace {

SimdLevel best_supported_level() noexcept {
  SimdLevel level = SimdLevel::sse2;
  if (simd_level_supported(SimdLevel::avx2)) level = SimdLevel::avx2;
  if (simd_level_supported(SimdLevel::avx512)) level = SimdLevel::avx512;
  return level;
}

/// A forcing the process cannot honour is a configuration error: say so and stop with exit code 2 (the code of a
/// refused config), rather than run at another level than the one asked for.
[[noreturn]] void refuse_isa(const char* what) noexcept {
  std::fputs("drillsim: ", stderr);
  std::fputs(what, stderr);
  std::fputs("\n", stderr);
  std::exit(2);
}

SimdLevel decide_level() noexcept {
  if (std::getenv("DRILLSIM_SIMD") != nullptr)
    refuse_isa(
        "the environment variable DRILLSIM_SIMD was renamed DRILLSIM_ISA (values baseline, avx2, avx512); "
        "unset DRILLSIM_SIMD");
  const char* requested = std::getenv("DRILLSIM_ISA");
  if (requested == nullptr) return best_supported_level();
  SimdLevel level = SimdLevel::sse2;
  if (std::strcmp(requested, "baseline") == 0 || std::strcmp(requested, "sse2") == 0)
    level = SimdLevel::sse2;
  else if (std::strcmp(requested, "avx2") == 0)
    level = SimdLevel::avx2;
  else if (std::strcmp(requested, "avx512") == 0)
    level = SimdLevel::avx512;
  else
    refuse_isa(
        "DRILLSIM_ISA must be one of baseline, avx2, avx512 (or unset: the CPU's best level); it is not one "
        "of them");
  if (!simd_level_supported(level)) {
    if (level == SimdLevel::avx2) refuse_isa("DRILLSIM_ISA=avx2, but this CPU lacks AVX2");
    refuse_isa("DRILLSIM_ISA=avx512, but this CPU lacks AVX-512F");
  }
  return level;
}

/// The ten round keys of Philox4x32-10 for (seed, stream, draw).
struct RoundKeys {
  std::uint32_t k0[10] = {}, k1[10] = {};
};

RoundKeys round_keys(const VariateKey& key, std::uint64_t draw) noexcept {
  r123::Philox4x64 derive;
  const r123::Philox4x64::key_type k = {{key.seed, key.stream}};
  const r123::Philox4x64::ctr_type c = {{draw, 0, 0, 0x6b65792d626c6f63ULL}};  // "key-bloc"
  const std::uint64_t word = derive(c, k)[0];
  RoundKeys keys;
  std::uint32_t a = static_cast<std::uint32_t>(word), b = static_cast<std::uint32_t>(word >> 32);
  for (int round = 0; round < 10; ++round) {
    keys.k0[round] = a;
    keys.k1[round] = b;
    a += 0x9E3779B9u;  // Random123's PHILOX_W32_0
    b += 0xBB67AE85u;  // PHILOX_W32_1
  }
  return keys;
}

}  // namespace

bool simd_level_supported(SimdLevel level) noexcept {
  switch (level) {
    case SimdLevel::sse2: return true;
    case SimdLevel::avx2: return __builtin_cpu_supports("avx2");
    case SimdLevel::avx512: return __builtin_cpu_supports("avx512f");
  }
  return false;
}

SimdLevel active_simd_level() noexcept {
  static const SimdLevel level = decide_level();  // immutable once set: the CPU and environment do not change
  return level;
}

namespace {
// Decide when the library loads, so a bad DRILLSIM_ISA stops the process before it does any work (and not in the
// middle of a run, on the first vectorised call).
[[maybe_unused]] const SimdLevel level_at_load = active_simd_level();
}  // namespace

const char* simd_level_name(SimdLevel level) noexcept {
  switch (level) {
    case SimdLevel::sse2: return "sse2";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::avx512: return "avx512";
  }
  return "unknown";
}

void fill_standard_normals(SimdLevel level, const VariateKey& first, std::size_t count, double* out,
                           std::uint64_t draw) noexcept {
  if (count == 0) return;
  const RoundKeys keys = round_keys(first, draw);
  switch (level) {
    case SimdLevel::avx512: simd_avx512::fill(keys.k0, keys.k1, first.sample, first.step, count, out); return;
    case SimdLevel::avx2: simd_avx2::fill(keys.k0, keys.k1, first.sample, first.step, count, out); return;
    case SimdLevel::sse2: break;
  }
  simd_sse2::fill(keys.k0, keys.k1, first.sample, first.step, count, out);
}

void fill_standard_normals(const VariateKey& first, std::size_t count, double* out, std::uint64_t draw) noexcept {
  fill_standard_normals(active_simd_level(), first, count, out, draw);
}

}  // namespace drillsim
