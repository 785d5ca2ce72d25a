// The right side of the Newmark step (eq 5.33) and the forward half of its E0 solve in one pass over the DOFs:
//   r_i = (-dt C v)_i + (-dt K (q + dt/2 v))_i   (+ the caller's terms for row i),   then r_i <- (L^-1 r)_i
// with L the unit lower factor of E0 = L D L^T. Row i is complete once rows 0..i-1 are, so the products, the
// caller's terms and the sweep of a row run while it is in L1, instead of five passes over the block (zero fill,
// mid-step displacement, two products, sweep). Each value sees the operations of those passes in their order:
// the products' terms by ascending column, then the caller's, then the sweep's by ascending column, so the bits
// are those of the separate passes (for finite states: an interior row's products skip its zero odd
// offsets but not other zero coefficients, and 0 x inf would be NaN where the separate products skipped the term).
#pragma once

#include <algorithm>
#include <cstddef>
#include <drillsim/banded.hpp>

namespace drillsim::at::detail {

/// Row i of the two products with explicit bounds (boundary rows, or a band wider than the fixed kernels).
[[gnu::always_inline]] inline void right_side_row(const banded::BandMatrix& damping,
                                                  const banded::BandMatrix& stiffness, const double* q, const double* v,
                                                  double half, double* r, std::size_t count, std::size_t i) noexcept {
  const std::size_t n = damping.size(), p = damping.half_bandwidth();
  const std::size_t first = i > p ? i - p : 0, last = std::min(n - 1, i + p);
  double* __restrict ri = r + i * count;
  for (std::size_t s = 0; s < count; ++s) ri[s] = 0.0;
  for (std::size_t j = first; j <= last; ++j) {
    const double a = damping.row(i)[j + p - i];
    if (a == 0.0) continue;
    const double* __restrict vj = v + j * count;
    for (std::size_t s = 0; s < count; ++s) ri[s] += a * vj[s];
  }
  for (std::size_t j = first; j <= last; ++j) {
    const double a = stiffness.row(i)[j + p - i];
    if (a == 0.0) continue;
    const double* __restrict qj = q + j * count;
    const double* __restrict vj = v + j * count;
    for (std::size_t s = 0; s < count; ++s) ri[s] += a * (qj[s] + half * vj[s]);
  }
}

/// Row i of the two products for a row whose band lies inside the matrix, the band width fixed at compile time
/// so that the terms unroll inside the vectorised loop over the columns and the sum stays in a register. Step 2:
/// only the even offsets from the diagonal (a string whose axial and torsional DOFs alternate and do not couple
/// in C and K, as the seed's bar: the odd offsets are zero, and skipping them is what the separate products did).
template <std::size_t P, std::size_t Step>
[[gnu::always_inline]] inline void right_side_interior(const banded::BandMatrix& damping,
                                                       const banded::BandMatrix& stiffness, const double* q,
                                                       const double* v, double half, double* r, std::size_t count,
                                                       std::size_t i) noexcept {
  constexpr std::size_t terms = 2 * P / Step + 1;
  double dc[terms], kc[terms];
  for (std::size_t o = 0; o < terms; ++o) dc[o] = damping.row(i)[o * Step], kc[o] = stiffness.row(i)[o * Step];
  const double* __restrict qb = q + (i - P) * count;
  const double* __restrict vb = v + (i - P) * count;
  double* __restrict ri = r + i * count;
  for (std::size_t s = 0; s < count; ++s) {
    double sum = 0.0;
    for (std::size_t o = 0; o < terms; ++o) sum += dc[o] * vb[o * Step * count + s];
    for (std::size_t o = 0; o < terms; ++o) sum += kc[o] * (qb[o * Step * count + s] + half * vb[o * Step * count + s]);
    ri[s] = sum;
  }
}

/// True if row i's odd offsets from the diagonal are zero in both matrices.
[[gnu::always_inline]] inline bool odd_offsets_zero(const banded::BandMatrix& damping,
                                                    const banded::BandMatrix& stiffness, std::size_t i) noexcept {
  const std::size_t p = damping.half_bandwidth();
  for (std::size_t o = 1; o < 2 * p + 1; o += 2)
    if (damping.row(i)[o] != 0.0 || stiffness.row(i)[o] != 0.0) return false;
  return true;
}

/// Row i of x <- L^-1 x, the terms by ascending column as in SymmetricBandFactor::forward.
template <std::size_t P>
[[gnu::always_inline]] inline void forward_row(const banded::SymmetricBandFactor& factor, double* r, std::size_t count,
                                               std::size_t i) noexcept {
  const double* lower = factor.lower_row(i);
  double* __restrict ri = r + i * count;
  if constexpr (P > 0)
    if (i >= P) {
      double lc[P];
      for (std::size_t k = 0; k < P; ++k) lc[k] = lower[k];
      for (std::size_t s = 0; s < count; ++s) {
        double x = ri[s];
        for (std::size_t d = P; d >= 1; --d) x -= lc[d - 1] * ri[s - d * count];
        ri[s] = x;
      }
      return;
    }
  const std::size_t p = factor.half_bandwidth(), first = i > p ? i - p : 0;
  for (std::size_t k = first; k < i; ++k) {
    const double l = lower[(i - k) - 1];
    const double* __restrict rk = r + k * count;
    for (std::size_t s = 0; s < count; ++s) ri[s] -= l * rk[s];
  }
}

/// The whole pass for a band of half width P (P = 0 means "any width": explicit bounds on every row).
/// hook(i, r_i) adds the caller's terms to row i (count values) before its sweep.
template <std::size_t P, class Hook>
[[gnu::always_inline]] inline void right_side_forward_fixed(const banded::BandMatrix& damping,
                                                            const banded::BandMatrix& stiffness,
                                                            const banded::SymmetricBandFactor& factor, const double* q,
                                                            const double* v, double half, double* r, std::size_t count,
                                                            Hook&& hook) noexcept {
  const std::size_t n = damping.size();
  for (std::size_t i = 0; i < n; ++i) {
    bool interior = false, done = false;
    if constexpr (P > 0) interior = i >= P && i + P < n;
    if constexpr (P > 0 && P % 2 == 0)
      if (interior && odd_offsets_zero(damping, stiffness, i)) {
        right_side_interior<P, 2>(damping, stiffness, q, v, half, r, count, i);
        interior = false, done = true;
      }
    if constexpr (P > 0)
      if (interior) right_side_interior<P, 1>(damping, stiffness, q, v, half, r, count, i);
    if (!interior && !done) right_side_row(damping, stiffness, q, v, half, r, count, i);
    hook(i, r + i * count);
    forward_row<P>(factor, r, count, i);
  }
}

/// Dispatch on the band's half width (the seed's bar elements: 2; fixed kernels up to 3).
template <class Hook>
[[gnu::always_inline]] inline void right_side_forward(const banded::BandMatrix& damping,
                                                      const banded::BandMatrix& stiffness,
                                                      const banded::SymmetricBandFactor& factor, const double* q,
                                                      const double* v, double half, double* r, std::size_t count,
                                                      Hook&& hook) noexcept {
  const bool same =
      stiffness.half_bandwidth() == damping.half_bandwidth() && factor.half_bandwidth() == damping.half_bandwidth();
  switch (same ? damping.half_bandwidth() : 0) {
    case 1: return right_side_forward_fixed<1>(damping, stiffness, factor, q, v, half, r, count, hook);
    case 2: return right_side_forward_fixed<2>(damping, stiffness, factor, q, v, half, r, count, hook);
    case 3: return right_side_forward_fixed<3>(damping, stiffness, factor, q, v, half, r, count, hook);
    default: return right_side_forward_fixed<0>(damping, stiffness, factor, q, v, half, r, count, hook);
  }
}

}  // namespace drillsim::at::detail
