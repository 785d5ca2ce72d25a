// Band storage, products and L D L^T solves: see drillsim/banded.hpp.
#include "drillsim/banded.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace drillsim::banded {

std::size_t measured_half_bandwidth(const double* dense, std::size_t n) noexcept {
  std::size_t p = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      if (dense[j * n + i] != 0.0) p = std::max(p, i > j ? i - j : j - i);
  return p;
}

BandMatrix::BandMatrix(const double* dense, std::size_t n, std::size_t half_bandwidth)
    : n_(n), p_(half_bandwidth), band_(n * (2 * half_bandwidth + 1), 0.0) {
  const std::size_t width = 2 * p_ + 1;
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = i > p_ ? i - p_ : 0; j <= std::min(n_ - 1, i + p_); ++j)
      band_[i * width + (j + p_ - i)] = dense[j * n_ + i];
}

double BandMatrix::operator()(std::size_t i, std::size_t j) const noexcept {
  if ((i > j ? i - j : j - i) > p_) return 0.0;
  return band_[i * (2 * p_ + 1) + (j + p_ - i)];
}

void BandMatrix::multiply(const double* x, double* y, std::size_t count) const noexcept {
  std::fill(y, y + n_ * count, 0.0);
  multiply_add(x, y, count);
}

namespace {
// The bodies of BandMatrix::multiply_add and SymmetricBandFactor::forward, cloned per instruction set (the same
// operations in the same order in every clone, so the same bits).
[[gnu::target_clones("avx512f", "avx2", "default")]] void band_multiply_add(const double* band, std::size_t n,
                                                                            std::size_t p, const double* __restrict x,
                                                                            double* __restrict y,
                                                                            std::size_t count) noexcept {
  const std::size_t width = 2 * p + 1;
  for (std::size_t i = 0; i < n; ++i) {
    double* __restrict yi = y + i * count;
    const std::size_t first = i > p ? i - p : 0, last = std::min(n - 1, i + p);
    for (std::size_t j = first; j <= last; ++j) {
      const double a = band[i * width + (j + p - i)];
      if (a == 0.0) continue;
      const double* __restrict xj = x + j * count;
      for (std::size_t s = 0; s < count; ++s) yi[s] += a * xj[s];
    }
  }
}

[[gnu::target_clones("avx512f", "avx2", "default")]] void forward_sweep(const double* lower, std::size_t n,
                                                                        std::size_t p, double* __restrict x,
                                                                        std::size_t count) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    double* __restrict xi = x + i * count;
    const std::size_t first = i > p ? i - p : 0;
    for (std::size_t k = first; k < i; ++k) {
      const double l = lower[i * p + (i - k) - 1];
      const double* __restrict xk = x + k * count;
      for (std::size_t s = 0; s < count; ++s) xi[s] -= l * xk[s];
    }
  }
}
}  // namespace

void BandMatrix::multiply_add(const double* x, double* y, std::size_t count) const noexcept {
  band_multiply_add(band_.data(), n_, p_, x, y, count);
}

SymmetricBandFactor::SymmetricBandFactor(const double* dense, std::size_t n, std::size_t half_bandwidth)
    : n_(n), p_(half_bandwidth), lower_(n * half_bandwidth, 0.0), inverse_pivot_(n, 0.0) {
  // Banded L D L^T: D_j = a_jj - sum_k L_jk^2 D_k, L_ij = (a_ij - sum_k L_ik L_jk D_k) / D_j, all sums over
  // the band only (fill-in stays inside it for a band matrix).
  std::vector<double> pivots(n, 0.0);
  const auto L = [&](std::size_t i, std::size_t j) -> double& { return lower_[i * p_ + (i - j) - 1]; };
  for (std::size_t j = 0; j < n_; ++j) {
    const std::size_t first = j > p_ ? j - p_ : 0;
    double d = dense[j * n_ + j];
    for (std::size_t k = first; k < j; ++k) d -= L(j, k) * L(j, k) * pivots[k];
    if (!(d > 0.0)) {
      std::ostringstream message;
      message.precision(17);
      message << "banded L D L^T: pivot " << d << " at row " << j
              << " is not positive (rule: the matrix must be symmetric positive definite)";
      throw std::invalid_argument(message.str());
    }
    pivots[j] = d;
    inverse_pivot_[j] = 1.0 / d;
    for (std::size_t i = j + 1; i <= std::min(n_ - 1, j + p_); ++i) {
      double a = dense[j * n_ + i];
      const std::size_t lowest = i > p_ ? i - p_ : 0;
      for (std::size_t k = std::max(first, lowest); k < j; ++k) a -= L(i, k) * L(j, k) * pivots[k];
      L(i, j) = a / d;
    }
  }
}

void SymmetricBandFactor::solve(double* x) const noexcept { solve(x, 1); }

void SymmetricBandFactor::solve(double* x, std::size_t count) const noexcept {
  forward(x, count);
  backward(x, count);
}

void SymmetricBandFactor::forward(double* x, std::size_t count) const noexcept {
  forward_sweep(lower_.data(), n_, p_, x, count);
}

namespace {
[[gnu::target_clones("avx512f", "avx2", "default")]] void backward_plain(const SymmetricBandFactor& factor, double* x,
                                                                         std::size_t count) noexcept {
  backward_rows(factor, x, count, [](std::size_t) {});
}
}  // namespace

void SymmetricBandFactor::backward(double* x, std::size_t count) const noexcept { backward_plain(*this, x, count); }

namespace {

/// Rows whose band lies inside the matrix, with the band width fixed at compile time so the loop over the
/// band unrolls inside the vectorised loop over the samples.
template <std::size_t P>
[[gnu::always_inline]] inline void combine_forward_interior(const BandMatrix& a, const double* __restrict y,
                                                            const BandMatrix& b, const double* __restrict z,
                                                            const double* f, const SymmetricBandFactor& factor,
                                                            double* __restrict x, std::size_t count,
                                                            std::size_t row) noexcept {
  const double* ar = a.row(row);
  const double* br = b.row(row);
  const double* lr = factor.lower_row(row);
  double ac[2 * P + 1], bc[2 * P + 1], lc[P + 1];
  for (std::size_t o = 0; o < 2 * P + 1; ++o) ac[o] = ar[o], bc[o] = br[o];
  for (std::size_t k = 0; k < P; ++k) lc[k] = lr[k];
  const double load = f != nullptr ? f[row] : 0.0;
  const double* __restrict yb = y + (row - P) * count;
  const double* __restrict zb = z + (row - P) * count;
  double* __restrict xi = x + row * count;
  for (std::size_t s = 0; s < count; ++s) {
    double acc = load;
    for (std::size_t o = 0; o < 2 * P + 1; ++o) acc += ac[o] * yb[o * count + s] + bc[o] * zb[o * count + s];
    for (std::size_t k = 1; k <= P; ++k) acc -= lc[k - 1] * xi[s - k * count];
    xi[s] = acc;
  }
}

/// Any row (boundary rows, or any band width): the same arithmetic with explicit bounds.
[[gnu::always_inline]] inline void combine_forward_row(const BandMatrix& a, const double* y, const BandMatrix& b,
                                                       const double* z, const double* f,
                                                       const SymmetricBandFactor& factor, double* x, std::size_t count,
                                                       std::size_t row) noexcept {
  const std::size_t n = a.size(), p = a.half_bandwidth();
  const std::size_t first = row > p ? row - p : 0, last = std::min(n - 1, row + p);
  double* __restrict xi = x + row * count;
  const double load = f != nullptr ? f[row] : 0.0;
  for (std::size_t s = 0; s < count; ++s) xi[s] = load;
  for (std::size_t j = first; j <= last; ++j) {
    const double ac = a.row(row)[j + p - row], bc = b.row(row)[j + p - row];
    const double* __restrict yj = y + j * count;
    const double* __restrict zj = z + j * count;
    for (std::size_t s = 0; s < count; ++s) xi[s] += ac * yj[s] + bc * zj[s];
  }
  for (std::size_t k = 1; k <= std::min(row, p); ++k) {
    const double l = factor.lower_row(row)[k - 1];
    const double* __restrict xk = x + (row - k) * count;
    for (std::size_t s = 0; s < count; ++s) xi[s] -= l * xk[s];
  }
}

template <std::size_t P>
[[gnu::always_inline]] inline void combine_forward_fixed(const BandMatrix& a, const double* y, const BandMatrix& b,
                                                         const double* z, const double* f,
                                                         const SymmetricBandFactor& factor, double* x,
                                                         std::size_t count) noexcept {
  const std::size_t n = a.size();
  for (std::size_t row = 0; row < n; ++row) {
    if (row >= P && row + P < n)
      combine_forward_interior<P>(a, y, b, z, f, factor, x, count, row);
    else
      combine_forward_row(a, y, b, z, f, factor, x, count, row);
  }
}

}  // namespace

[[gnu::target_clones("avx512f", "avx2", "default")]] void combine_forward(const BandMatrix& a, const double* y,
                                                                          const BandMatrix& b, const double* z,
                                                                          const double* f,
                                                                          const SymmetricBandFactor& factor, double* x,
                                                                          std::size_t count) noexcept {
  switch (a.half_bandwidth()) {
    case 0: return combine_forward_fixed<0>(a, y, b, z, f, factor, x, count);
    case 1: return combine_forward_fixed<1>(a, y, b, z, f, factor, x, count);
    case 2: return combine_forward_fixed<2>(a, y, b, z, f, factor, x, count);
    case 3: return combine_forward_fixed<3>(a, y, b, z, f, factor, x, count);
    default:
      for (std::size_t row = 0; row < a.size(); ++row) combine_forward_row(a, y, b, z, f, factor, x, count, row);
  }
}

}  // namespace drillsim::banded
