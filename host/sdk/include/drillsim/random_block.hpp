// Vectorised counter-based normals: one standard normal per sample of a block, at one (seed, stream, step).
//
// The generator (docs/seed-deviations.md, "white-noise variates"):
//   key   (k0, k1) = the first word of Philox4x64-10 at key (seed, stream), counter (draw, 0, 0, "key-bloc"),
//   group g = floor(sample / 2): Philox4x32-10 (Salmon et al. 2011, "Parallel random numbers: as easy as
//         1, 2, 3") at key (k0, k1) and counter (g mod 2^32, g / 2^32, step mod 2^32, step / 2^32) gives the
//         words r0..r3; u1 = open_unit(r0 2^32 + r1), u2 = open_unit(r2 2^32 + r3) (52-bit uniforms on (0, 1));
//   Box-Muller (Box and Muller 1958): sample 2g takes sqrt(-2 ln u1) cos(2 pi u2), sample 2g + 1 its sine.
// Every value is a pure function of (seed, stream, sample, step, draw): it does not depend on where a block
// starts or ends, on the thread or rank that draws it, or on the instruction set. ln, sin and cos are this
// library's own (fdlibm's polynomials, within 1 ulp of the correctly rounded values) written with the same
// operations in the same order for every vector width and compiled without FMA contraction, so the SSE2,
// AVX2 and AVX-512 code paths give the same bits (tests/random/test_random_block.cpp runs each one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/random.hpp>

namespace drillsim {

/// Instruction-set levels of the vectorised kernels: baseline x86-64 (SSE2, 2 lanes), AVX2 (4 lanes),
/// AVX-512F (8 lanes).
enum class SimdLevel : int { sse2 = 0, avx2 = 1, avx512 = 2 };

/// Whether this CPU (and its operating system) can run `level`.
[[nodiscard]] bool simd_level_supported(SimdLevel level) noexcept;
/// The level every vectorised kernel of drillsim uses (these normals and the banded block kernels of
/// drillsim/banded.hpp): the highest this CPU supports, or the one the environment variable DRILLSIM_ISA forces
/// (baseline, avx2 or avx512; "sse2" is accepted for baseline). Decided once, when the SDK library loads, and
/// never changed. A value that is not one of those, or a level this CPU lacks, is refused: a message on stderr
/// and exit code 2, before any work (so is the old name DRILLSIM_SIMD). The results do not depend on the level
/// (tests/numerics/isa_levels.sh forces each one and compares the bits).
[[nodiscard]] SimdLevel active_simd_level() noexcept;
[[nodiscard]] const char* simd_level_name(SimdLevel level) noexcept;

/// Standard normals of the samples [first.sample, first.sample + count) at (first.seed, first.stream,
/// first.step) and `draw`, written to out[0..count), by the generator above at active_simd_level().
void fill_standard_normals(const VariateKey& first, std::size_t count, double* out, std::uint64_t draw = 0) noexcept;
/// The same at a given level (which must be supported: tests and benchmarks compare the levels).
void fill_standard_normals(SimdLevel level, const VariateKey& first, std::size_t count, double* out,
                           std::uint64_t draw = 0) noexcept;

}  // namespace drillsim
