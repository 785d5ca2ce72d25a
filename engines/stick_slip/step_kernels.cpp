#include "step_kernels.hpp"

#include <cmath>
#include <cstring>
#include <drillsim/random_block.hpp>
#include <limits>

namespace drillsim::sdof {

namespace {  // the copies are internal: close_common() below picks one

namespace simd_sse2 {
constexpr std::size_t lanes = 2;
#include "step_kernels.inc"
}  // namespace simd_sse2

#pragma GCC push_options
#pragma GCC target("avx2")
namespace simd_avx2 {
constexpr std::size_t lanes = 4;
#include "step_kernels.inc"
}  // namespace simd_avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
namespace simd_avx512 {
constexpr std::size_t lanes = 8;
#include "step_kernels.inc"
}  // namespace simd_avx512
#pragma GCC pop_options

}  // namespace

void predict_all(const StepBlock& step) noexcept {
  switch (active_simd_level()) {
    case SimdLevel::avx512: return simd_avx512::predict_all(step);
    case SimdLevel::avx2: return simd_avx2::predict_all(step);
    case SimdLevel::sse2: break;
  }
  simd_sse2::predict_all(step);
}

std::size_t close_common(const StepBlock& step) noexcept {
  switch (active_simd_level()) {
    case SimdLevel::avx512: return simd_avx512::close_common(step);
    case SimdLevel::avx2: return simd_avx2::close_common(step);
    case SimdLevel::sse2: break;
  }
  return simd_sse2::close_common(step);
}

}  // namespace drillsim::sdof
