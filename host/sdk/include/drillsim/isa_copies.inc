// One copy of a kernel file per instruction-set level, the copy that runs picked at run time by
// active_simd_level() (drillsim/random_block.hpp: the CPU's best level, or the one DRILLSIM_ISA forces), so one
// binary runs on any x86-64 and a test can run every level. Explicit copies rather than
// [[gnu::target_clones]]: an ifunc resolver always picks the CPU's best and cannot be forced.
//
// Use, after #include <drillsim/random_block.hpp> (this file includes nothing: it is read inside a namespace), and
// inside the namespace the copies belong to (an unnamed one keeps them out of the library's interface):
//
//     #define DRILLSIM_ISA_KERNELS "my_kernels.inc"
//     #include <drillsim/isa_copies.inc>
//     ...
//     void my_kernel(const double* x, double* y, std::size_t n) noexcept {
//       DRILLSIM_ISA_DISPATCH(my_kernel_any, x, y, n);  // returns simd_<level>::my_kernel_any(x, y, n)
//     }
//
// my_kernels.inc is then compiled three times, in namespaces simd_sse2, simd_avx2 (#pragma GCC target("avx2"))
// and simd_avx512 (target("avx512f")), each with `constexpr std::size_t lanes` (doubles per vector: 2, 4, 8) and
// the macro DRILLSIM_ISA_LANES (the same number, for #if). Helpers the kernels share belong inside the kernel
// file (as `inline`, or [[gnu::always_inline]] when they pass GCC vectors): a function defined outside it is
// compiled once, at the baseline level. A lambda passed to a template defined outside the kernel file (such as
// banded::backward_rows) must not be [[gnu::always_inline]]: the lambda has the copy's level, the template's
// instantiation the baseline, and GCC refuses to inline the wider into the narrower. Mark the kernel that passes
// it [[gnu::flatten]] instead: the template is inlined into the kernel, and the lambda into that.
//
// The source file that includes this one is declared in CMake with drillsim_isa_copies(<source>...)
// (cmake/DrillsimPlugin.cmake), which
//   - compiles it with -ffp-contract=off: AVX-512F brings FMA, and a fused multiply-add would give the AVX-512
//     copy other bits than the others. With the same operations in the same order in every copy, every level
//     gives the same bits (the tests force each level through DRILLSIM_ISA and compare bytes);
//   - puts the source's folder on the quoted include path (-iquote), where the #include below finds the kernel
//     file (a quoted include looks first beside the file it is in: this one).
// The file can be included again for another kernel file (the namespaces are reopened).
#ifndef DRILLSIM_ISA_KERNELS
#error "define DRILLSIM_ISA_KERNELS as the quoted name of the kernel file before including drillsim/isa_copies.inc"
#endif

namespace simd_sse2 {
#define DRILLSIM_ISA_LANES 2
constexpr std::size_t lanes = DRILLSIM_ISA_LANES;
#include DRILLSIM_ISA_KERNELS
#undef DRILLSIM_ISA_LANES
}  // namespace simd_sse2

#pragma GCC push_options
#pragma GCC target("avx2")
namespace simd_avx2 {
#define DRILLSIM_ISA_LANES 4
constexpr std::size_t lanes = DRILLSIM_ISA_LANES;
#include DRILLSIM_ISA_KERNELS
#undef DRILLSIM_ISA_LANES
}  // namespace simd_avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
namespace simd_avx512 {
#define DRILLSIM_ISA_LANES 8
constexpr std::size_t lanes = DRILLSIM_ISA_LANES;
#include DRILLSIM_ISA_KERNELS
#undef DRILLSIM_ISA_LANES
}  // namespace simd_avx512
#pragma GCC pop_options

#undef DRILLSIM_ISA_KERNELS

#ifndef DRILLSIM_ISA_DISPATCH
/// Returns the active level's copy of `kernel` called with the arguments (a void kernel too).
#define DRILLSIM_ISA_DISPATCH(kernel, ...)                                       \
  switch (::drillsim::active_simd_level()) {                                     \
    case ::drillsim::SimdLevel::avx512: return simd_avx512::kernel(__VA_ARGS__); \
    case ::drillsim::SimdLevel::avx2: return simd_avx2::kernel(__VA_ARGS__);     \
    case ::drillsim::SimdLevel::sse2: break;                                     \
  }                                                                              \
  return simd_sse2::kernel(__VA_ARGS__)
#endif
