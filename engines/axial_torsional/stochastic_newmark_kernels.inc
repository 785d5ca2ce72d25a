// The covariance kernel of stochastic_newmark.cpp, compiled there once per instruction-set level
// (drillsim/isa_copies.inc).

/// Rounding makes the two triangles of A1 P A1^T drift apart by ~1e-16 relative per step, so P is kept exactly
/// symmetric: P_ij = P_ji = ((P_ij + u_ij) + (P_ji + u_ij)) / 2 with u = a a^T + b b^T the two unit noises'
/// responses (a, b null: u = 0), in one pass of 16 x 16 tile pairs so that the column reads stay in L1. Each value
/// sees the operations of the former separate passes (P += a a^T + b b^T row by row, then the average: a_j a_i is
/// a_i a_j exactly). One copy per instruction-set level; compiled without contraction, so every copy gives the
/// same bits.
void add_noise_and_symmetrise(double* P, const double* a, const double* b, std::size_t m) noexcept {
  constexpr std::size_t tile = 16;
  const bool noise = a != nullptr;
  for (std::size_t i0 = 0; i0 < m; i0 += tile)
    for (std::size_t j0 = i0; j0 < m; j0 += tile)
      for (std::size_t i = i0; i < std::min(m, i0 + tile); ++i) {
        double* __restrict row = P + i * m;
        if (noise && j0 == i0) row[i] += a[i] * a[i] + b[i] * b[i];
        for (std::size_t j = std::max(j0, i + 1); j < std::min(m, j0 + tile); ++j) {
          const double u = noise ? a[i] * a[j] + b[i] * b[j] : 0.0;
          const double upper = noise ? row[j] + u : row[j], lower = noise ? P[j * m + i] + u : P[j * m + i];
          const double average = 0.5 * (upper + lower);
          row[j] = average;
          P[j * m + i] = average;
        }
      }
}
