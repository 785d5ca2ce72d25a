// Band storage, products and L D L^T solves: see drillsim/banded.hpp.
#include "drillsim/banded.hpp"

#include <algorithm>
#include <drillsim/random_block.hpp>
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

// The block kernels, compiled once per instruction-set level (banded_kernels.inc, drillsim/isa_copies.inc); which
// copy runs is the level of drillsim/random_block.hpp's active_simd_level() (DRILLSIM_ISA forces it).
namespace {  // internal: the copies are not part of the library's interface
#define DRILLSIM_ISA_KERNELS "banded_kernels.inc"
#include <drillsim/isa_copies.inc>
}  // namespace

void BandMatrix::multiply_add(const double* x, double* y, std::size_t count) const noexcept {
  DRILLSIM_ISA_DISPATCH(band_multiply_add, band_.data(), n_, p_, x, y, count);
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
  DRILLSIM_ISA_DISPATCH(forward_sweep, lower_.data(), n_, p_, x, count);
}

void SymmetricBandFactor::backward(double* x, std::size_t count) const noexcept {
  DRILLSIM_ISA_DISPATCH(backward_plain, *this, x, count);
}

void combine_forward(const BandMatrix& a, const double* y, const BandMatrix& b, const double* z, const double* f,
                     const SymmetricBandFactor& factor, double* x, std::size_t count) noexcept {
  DRILLSIM_ISA_DISPATCH(combine_forward_any, a, y, b, z, f, factor, x, count);
}

}  // namespace drillsim::banded
