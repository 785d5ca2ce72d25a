#include "sampler_kernels.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "right_side_sweep.hpp"

namespace drillsim::at::kernels {

namespace {  // the copies are internal: the functions below pick one

/// The caller's terms of row i in the order of the former separate passes (eq 5.33's right side). Defined outside
/// the copies' target regions: right_side_sweep.hpp's templates are, and GCC inlines a baseline function into an
/// AVX2 or AVX-512F one, not the reverse; once inlined, its loops vectorise at the copy's level.
struct RowHook {
  RowHook(const RowTerms& terms, std::size_t samples)
      : dt(terms.dt),
        half(terms.half),
        static_load(terms.load),
        bridge_force(terms.bridge_force),
        bridge_normal(terms.bridge_normal),
        noise(terms.noise),
        wob(terms.wob),
        tob(terms.tob),
        motor_torque(terms.motor_torque),
        noise_dof(terms.noise_dof),
        axial(terms.axial),
        torsional(terms.torsional),
        top(terms.top),
        count(samples) {}

  [[gnu::always_inline]] void operator()(std::size_t i, double* __restrict row) const noexcept {
    // Local copies: through the members every row write could alias the pointers, and the loops would not
    // vectorise.
    const double* __restrict normal = bridge_normal;
    const double* __restrict w = noise;
    const double* __restrict weight = wob;
    const double* __restrict torque = tob;
    const double* __restrict motor = motor_torque;
    const std::size_t samples = count;
    const double f = dt * static_load[i];
    for (std::size_t s = 0; s < samples; ++s) row[s] += f;
    if (bridge_force != nullptr && bridge_force[i] != 0.0) {
      const double c = bridge_force[i];
      for (std::size_t s = 0; s < samples; ++s) row[s] -= c * normal[s];
    }
    if (i == noise_dof)
      for (std::size_t s = 0; s < samples; ++s) row[s] += dt * w[s];
    if (i == axial)
      for (std::size_t s = 0; s < samples; ++s) row[s] -= half * weight[s];
    if (i == torsional)
      for (std::size_t s = 0; s < samples; ++s) row[s] -= half * torque[s];
    if (motor != nullptr && i == top)
      for (std::size_t s = 0; s < samples; ++s) row[s] += dt * motor[s];
  }

  double dt, half;
  const double* static_load;
  const double* bridge_force;
  const double* bridge_normal;
  const double* noise;
  const double* wob;
  const double* tob;
  const double* motor_torque;
  std::size_t noise_dof, axial, torsional, top, count;
};

#define DRILLSIM_ISA_KERNELS "sampler_kernels.inc"
#include <drillsim/isa_copies.inc>

}  // namespace

// A level the CPU lacks is never passed (SamplerSettings::simd_level is checked by the sampler).
#define DRILLSIM_SAMPLER_DISPATCH(level, name, ...)                \
  switch (level) {                                                 \
    case SimdLevel::avx512: return simd_avx512::name(__VA_ARGS__); \
    case SimdLevel::avx2: return simd_avx2::name(__VA_ARGS__);     \
    case SimdLevel::sse2: break;                                   \
  }                                                                \
  return simd_sse2::name(__VA_ARGS__)

void right_side_forward(SimdLevel level, const banded::BandMatrix& damping, const banded::BandMatrix& stiffness,
                        const banded::SymmetricBandFactor& factor, const double* q, const double* v,
                        const RowTerms& terms, double* r, std::size_t count) noexcept {
  DRILLSIM_SAMPLER_DISPATCH(level, right_side_forward, damping, stiffness, factor, q, v, terms, r, count);
}

void backward_rows(SimdLevel level, const banded::SymmetricBandFactor& factor, double* r, std::size_t count,
                   std::size_t begin, std::size_t end) noexcept {
  DRILLSIM_SAMPLER_DISPATCH(level, backward_rows, factor, r, count, begin, end);
}

void backward_rows_and_advance(SimdLevel level, const banded::SymmetricBandFactor& factor, const Advance& step,
                               std::size_t begin, std::size_t end) noexcept {
  DRILLSIM_SAMPLER_DISPATCH(level, backward_rows_and_advance, factor, step, begin, end);
}

void advance_rows(SimdLevel level, const Advance& step, std::size_t begin, std::size_t end) noexcept {
  DRILLSIM_SAMPLER_DISPATCH(level, advance_rows, step, begin, end);
}

NewtonPass newton_pass(SimdLevel level, const NewtonBlock& block) noexcept {
  DRILLSIM_SAMPLER_DISPATCH(level, newton_pass, block);
}

#undef DRILLSIM_SAMPLER_DISPATCH

}  // namespace drillsim::at::kernels
