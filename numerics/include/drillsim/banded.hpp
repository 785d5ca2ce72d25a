// Banded matrices for the hot loops of structural integrators: a band of half-bandwidth p (tridiagonal for a
// string of two-node bar elements, p = 1) stored by rows, its product with a block of vectors, and the L D L^T
// factorisation of a symmetric positive definite band, factorised once and solved for many right-hand sides.
//
// The block kernels are compiled three times (AVX-512F, AVX2 and the baseline x86-64) and the copy that runs is the
// level of drillsim/random_block.hpp's active_simd_level(): the CPU's best, or the one the environment variable
// DRILLSIM_ISA forces (baseline, avx2, avx512; decided once when the SDK loads, refused with exit code 2 if unknown
// or beyond the CPU). They are compiled without floating-point contraction (-ffp-contract=off: AVX-512F has FMA),
// so every copy does the same operations in the same order and gives bit-identical results
// (tests/numerics/isa_levels.sh forces each level and compares the bits). backward_rows below is inline: it runs
// at the level its caller is compiled for.
//
// Blocks of vectors are in structure-of-arrays layout: component i of vector s is x[i * count + s], so every
// inner loop runs over the samples of a block with unit stride (vectorised), and the sequential sweeps of a
// banded solve run over the DOFs outside it. Cost per vector: (2p + 1) n multiply-adds for a product,
// (2p + 1) n for a solve, against n^2 for a dense inverse.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace drillsim::banded {

/// Largest |i - j| with a_ij != 0 in a dense column-major n x n matrix.
[[nodiscard]] std::size_t measured_half_bandwidth(const double* dense, std::size_t n) noexcept;

/// A general (not necessarily symmetric) band matrix: row i holds a_ij for j = i - p .. i + p.
class BandMatrix {
 public:
  BandMatrix() = default;
  /// Copies the band |i - j| <= p of a dense column-major n x n matrix; entries outside it are ignored (check
  /// them with measured_half_bandwidth first).
  BandMatrix(const double* dense, std::size_t n, std::size_t half_bandwidth);

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] std::size_t half_bandwidth() const noexcept { return p_; }
  /// a_ij (0 outside the band).
  [[nodiscard]] double operator()(std::size_t i, std::size_t j) const noexcept;
  /// The 2p + 1 stored coefficients of row i, for columns i - p .. i + p (zeros outside the matrix).
  [[nodiscard]] const double* row(std::size_t i) const noexcept { return band_.data() + i * (2 * p_ + 1); }

  /// y = A x for `count` vectors (structure of arrays). x and y must not overlap.
  void multiply(const double* x, double* y, std::size_t count) const noexcept;
  /// y += A x.
  void multiply_add(const double* x, double* y, std::size_t count) const noexcept;

 private:
  std::size_t n_ = 0, p_ = 0;
  std::vector<double> band_;  // row i at band_[i * (2p + 1)], column j at offset j - i + p
};

/// L D L^T factorisation of a symmetric positive definite band matrix (no pivoting is needed for SPD).
class SymmetricBandFactor {
 public:
  SymmetricBandFactor() = default;
  /// Factorises the band of a dense column-major symmetric matrix (lower triangle read). Throws
  /// std::invalid_argument naming the row if a pivot is not positive (the matrix is not positive definite).
  SymmetricBandFactor(const double* dense, std::size_t n, std::size_t half_bandwidth);

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] std::size_t half_bandwidth() const noexcept { return p_; }
  /// D_ii, the pivots (all > 0).
  [[nodiscard]] double pivot(std::size_t i) const noexcept { return 1.0 / inverse_pivot_[i]; }
  [[nodiscard]] double inverse_pivot(std::size_t i) const noexcept { return inverse_pivot_[i]; }
  /// L(i, i - k) for k = 1..p (zeros above row 0).
  [[nodiscard]] const double* lower_row(std::size_t i) const noexcept { return lower_.data() + i * p_; }

  /// Solves A x = b in place for one vector.
  void solve(double* x) const noexcept;
  /// Solves in place for `count` right-hand sides (structure of arrays).
  void solve(double* x, std::size_t count) const noexcept;
  /// The two halves of a block solve: forward gives y = L^-1 b, backward then x = L^-T D^-1 y. Between them
  /// the last DOF is already known, x_{n-1} = y_{n-1} / D_{n-1}, and a force added to the last row of b
  /// only changes y_{n-1}: a caller can close a condition at the last DOF before the backward sweep.
  void forward(double* x, std::size_t count) const noexcept;
  void backward(double* x, std::size_t count) const noexcept;

 private:
  std::size_t n_ = 0, p_ = 0;
  std::vector<double> lower_;          // L(i, i - k), k = 1..p, at lower_[i * p + k - 1] (0 above row 0)
  std::vector<double> inverse_pivot_;  // 1 / D_ii
};

/// Backward sweep x <- L^-T D^-1 x for `count` vectors (the second half of a solve), calling row_done(i) as
/// soon as row i is final (rows n - 1 down to 0), so a caller can fuse its own update of that row while it is in
/// cache. factor.backward(x, count) is this with nothing to fuse. (Sweeping a block in chunks of 32 samples to
/// keep a chunk in L1 was measured slower: the rows of a 64-100-sample block stream well from L2.)
template <class RowDone>
[[gnu::always_inline]] inline void backward_rows(const SymmetricBandFactor& factor, double* x, std::size_t count,
                                                 RowDone&& row_done) noexcept {
  const std::size_t n = factor.size(), p = factor.half_bandwidth();
  for (std::size_t i = n; i-- > 0;) {
    double* __restrict xi = x + i * count;
    const double inverse = factor.inverse_pivot(i);
    if (p == 1 && i + 1 < n) {
      const double l = factor.lower_row(i + 1)[0];
      const double* __restrict next = x + (i + 1) * count;
      for (std::size_t s = 0; s < count; ++s) xi[s] = xi[s] * inverse - l * next[s];
    } else {
      for (std::size_t s = 0; s < count; ++s) xi[s] *= inverse;
      for (std::size_t k = i + 1; k <= std::min(n - 1, i + p); ++k) {
        const double l = factor.lower_row(k)[k - i - 1];
        const double* __restrict xk = x + k * count;
        for (std::size_t s = 0; s < count; ++s) xi[s] -= l * xk[s];
      }
    }
    row_done(i);
  }
}

/// The right-hand side of one implicit step and its forward sweep, in one pass over the DOFs, for `count`
/// vectors (structure of arrays):  x = A y + B z (+ f_i broadcast to every vector when f is not null), then
/// x <- L^-1 x with the factor's unit lower triangle. A, B and the factor share n and p; x must not overlap
/// y or z. Follow with factor.backward(x, count) for the solution.
void combine_forward(const BandMatrix& a, const double* y, const BandMatrix& b, const double* z, const double* f,
                     const SymmetricBandFactor& factor, double* x, std::size_t count) noexcept;

}  // namespace drillsim::banded
