// The block passes of newmark_step.cpp, compiled there once per instruction-set level (drillsim/isa_copies.inc);
// the file is compiled without contraction, so every level gives the same bits.

/// The end of a step: q += dt/2 (2 v + r), v += r (r = v' - v).
void close_step(double* __restrict q, double* __restrict v, const double* __restrict r, double half,
                std::size_t size) noexcept {
  for (std::size_t k = 0; k < size; ++k) {
    q[k] += half * (2.0 * v[k] + r[k]);
    v[k] += r[k];
  }
}

/// row -= g y1 + h y2 (the Woodbury correction of one row).
void woodbury_row(double* __restrict row, double g, double h, const double* __restrict y1, const double* __restrict y2,
                  std::size_t columns) noexcept {
  for (std::size_t k = 0; k < columns; ++k) row[k] -= g * y1[k] + h * y2[k];
}

/// The right side of eq 5.33 for a block without impulse or bridge (the covariance's columns), K_eq's column
/// update and C_eq's diagonal update added to their rows, and the forward sweep of the E0 solve, in one pass
/// (right_side_sweep.hpp): per value the operations of mid_step, the two products, the updates and the sweep.
[[gnu::flatten]] void right_side_forward_updated(const banded::BandMatrix& damping, const banded::BandMatrix& stiffness,
                                                 const banded::SymmetricBandFactor& factor, const double* q,
                                                 const double* v, double half, double dt, const StiffnessUpdate& update,
                                                 const DampingUpdate& damping_update, double* r,
                                                 std::size_t columns) noexcept {
  const double* __restrict qc = q + update.column * columns;
  const double* __restrict vc = v + update.column * columns;
  const double* __restrict vt = v + damping_update.dof * columns;
  detail::right_side_forward(damping, stiffness, factor, q, v, half, r, columns,
                             [&](std::size_t i, double* __restrict ri) {
                               for (const auto& [row, value] : update.entries) {
                                 if (row != i) continue;
                                 const double a = -dt * value;
                                 for (std::size_t k = 0; k < columns; ++k) ri[k] += a * (qc[k] + half * vc[k]);
                               }
                               if (damping_update.value != 0.0 && damping_update.dof == i) {
                                 const double a = -dt * damping_update.value;
                                 for (std::size_t k = 0; k < columns; ++k) ri[k] += a * vt[k];
                               }
                             });
}

/// The backward sweep of the E0 solve, the Woodbury rows and the end of the step in one pass, row by row from the
/// bottom: r_i -= g_i y1 + h_i y2 (rows with g_i or h_i nonzero), then q += dt/2 (2 v + r), v += r. The Woodbury
/// coefficients y = S^-1 (z_c, z_t) need rows c and t of z = E0^-1 b, so the rows below them (the last rows:
/// the bit's) wait until the sweep has passed both. Each value sees the operations of the sweep, woodbury_row and
/// close_step in their order; r keeps z (the correction goes into q and v only).
[[gnu::flatten]] void backward_and_close(const banded::SymmetricBandFactor& factor, double* q, double* v, double* r,
                                         const CloseTerms& terms, double half, std::size_t columns) noexcept {
  const std::size_t n = factor.size(), m = 2 * n;
  const bool stiffness = terms.g != nullptr, damped = terms.h != nullptr;
  const std::size_t ready = stiffness && damped ? std::min(terms.column, terms.dof)
                            : stiffness         ? terms.column
                            : damped            ? terms.dof
                                                : n;
  double* __restrict y1 = terms.y1;
  double* __restrict y2 = terms.y2;
  double* __restrict out = terms.transposed;
  const auto close = [&](std::size_t i) __attribute__((always_inline)) {
    const double gi = stiffness ? terms.g_weight * terms.g[i] : 0.0;
    const double hi = damped ? terms.h_weight * terms.h[i] : 0.0;
    double* __restrict qi = q + i * columns;
    double* __restrict vi = v + i * columns;
    const double* __restrict ri = r + i * columns;
    const bool corrected = gi != 0.0 || hi != 0.0;
    for (std::size_t k = 0; k < columns; ++k) {
      const double x = corrected ? ri[k] - (gi * y1[k] + hi * y2[k]) : ri[k];
      const double position = qi[k] + half * (2.0 * vi[k] + x), rate = vi[k] + x;
      if (out != nullptr) {
        out[k * m + i] = position;
        out[k * m + n + i] = rate;
      } else {
        qi[k] = position;
        vi[k] = rate;
      }
    }
  };
  banded::backward_rows(factor, r, columns, [&](std::size_t i) {
    if (i > ready) return;
    if (i == ready) {
      const double* zc = r + terms.column * columns;
      const double* zt = r + terms.dof * columns;
      const double* S = terms.capacitance;
      for (std::size_t k = 0; k < columns; ++k) {
        const double first = stiffness ? zc[k] : 0.0, second = damped ? zt[k] : 0.0;
        y1[k] = S[0] * first + S[1] * second;
        y2[k] = S[2] * first + S[3] * second;
      }
      for (std::size_t row = n - 1; row > ready; --row) close(row);
    }
    close(i);
  });
}

/// w = q + dt/2 v.
void mid_step(const double* __restrict q, const double* __restrict v, double half, double* __restrict w,
              std::size_t size) noexcept {
  for (std::size_t k = 0; k < size; ++k) w[k] = q[k] + half * v[k];
}
