// The block kernels of drillsim/banded.hpp, written once and included by banded.cpp once per instruction set,
// inside that set's namespace and `#pragma GCC target` (the same operations in the same order in every copy, and
// banded.cpp is compiled with -ffp-contract=off, so every copy gives the same bits). Only the functions the
// dispatcher calls are exported from the copy's namespace; the helpers are inline.

inline void band_multiply_add(const double* band, std::size_t n, std::size_t p, const double* __restrict x,
                              double* __restrict y, std::size_t count) noexcept {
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

inline void forward_sweep(const double* lower, std::size_t n, std::size_t p, double* __restrict x,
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

inline void backward_plain(const SymmetricBandFactor& factor, double* x, std::size_t count) noexcept {
  backward_rows(factor, x, count, [](std::size_t) {});
}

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

inline void combine_forward_any(const BandMatrix& a, const double* y, const BandMatrix& b, const double* z,
                                const double* f, const SymmetricBandFactor& factor, double* x,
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
