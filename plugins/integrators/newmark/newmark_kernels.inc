// The kernel of newmark.cpp, compiled there once per instruction-set level (drillsim/isa_copies.inc); the file is
// compiled without contraction, so every level gives the same bits.

/// Backward sweep fused with the update a = x, q += beta dt^2 a, v += gamma dt a.
[[gnu::flatten]] void backward_and_update(const banded::SymmetricBandFactor& factor, double* x, double* a, double* q,
                                          double* v, double qa, double va, std::size_t count) noexcept {
  banded::backward_rows(factor, x, count, [&](std::size_t i) {
    const double* __restrict xi = x + i * count;
    double* __restrict ai = a + i * count;
    double* __restrict qi = q + i * count;
    double* __restrict vi = v + i * count;
    for (std::size_t s = 0; s < count; ++s) {
      ai[s] = xi[s];
      qi[s] += qa * xi[s];
      vi[s] += va * xi[s];
    }
  });
}
