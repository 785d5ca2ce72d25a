// The kernels of sampler_kernels.hpp, written once and included by sampler_kernels.cpp once per instruction set
// through drillsim/isa_copies.inc (that set's namespace and `#pragma GCC target`), with `lanes` doubles per
// vector (2, 4, 8). The band passes are plain loops over the samples (GCC vectorises them); the Newton pass uses
// GCC vector extensions, since GCC 12 turns the selects of a plain loop back into branches. The file is compiled
// with -ffp-contract=off: no copy fuses a multiply and an add, and each lane does the IEEE operations of the
// scalar tail in the same order.

using vector_double = double __attribute__((vector_size(8 * lanes)));
using vector_mask = std::int64_t __attribute__((vector_size(8 * lanes)));

[[gnu::always_inline]] inline vector_double load(const double* p) noexcept {
  vector_double value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

[[gnu::always_inline]] inline void store(double* p, const vector_double& value) noexcept {
  std::memcpy(p, &value, sizeof value);
}

// The copy's packed square root intrinsic (drillsim/isa_copies.inc defines DRILLSIM_ISA_LANES per copy).
#if DRILLSIM_ISA_LANES == 2
#define DRILLSIM_PACKED_SQRT _mm_sqrt_pd
#define DRILLSIM_PACKED_TYPE __m128d
#elif DRILLSIM_ISA_LANES == 4
#define DRILLSIM_PACKED_SQRT _mm256_sqrt_pd
#define DRILLSIM_PACKED_TYPE __m256d
#else
#define DRILLSIM_PACKED_SQRT(x) \
  _mm512_maskz_sqrt_pd(static_cast<__mmask8>(0xff), x)  // _mm512_sqrt_pd: -Wmaybe-uninitialized
#define DRILLSIM_PACKED_TYPE __m512d
#endif

/// The packed square root (correctly rounded, as std::sqrt).
[[gnu::always_inline]] inline vector_double square_root(const vector_double& x) noexcept {
  return reinterpret_cast<vector_double>(DRILLSIM_PACKED_SQRT(reinterpret_cast<DRILLSIM_PACKED_TYPE>(x)));
}

void right_side_forward(const banded::BandMatrix& damping, const banded::BandMatrix& stiffness,
                        const banded::SymmetricBandFactor& factor, const double* q, const double* v,
                        const RowTerms& terms, double* r, std::size_t count) noexcept {
  detail::right_side_forward(damping, stiffness, factor, q, v, terms.half, r, count, RowHook(terms, count));
}

/// Row i of x <- L^-T D^-1 x: banded::backward_rows's operations for that row, in its order.
[[gnu::always_inline]] inline void backward_row(const banded::SymmetricBandFactor& factor, double* x, std::size_t count,
                                                std::size_t i) noexcept {
  const std::size_t n = factor.size(), p = factor.half_bandwidth();
  double* __restrict xi = x + i * count;
  const double inverse = factor.inverse_pivot(i);
  if (p == 1 && i + 1 < n) {
    const double l = factor.lower_row(i + 1)[0];
    const double* __restrict next = x + (i + 1) * count;
    for (std::size_t s = 0; s < count; ++s) xi[s] = xi[s] * inverse - l * next[s];
    return;
  }
  if (p == 2 && i + 2 < n) {  // the seed's bar: the row's two terms in a register (the same order as below)
    const double l1 = factor.lower_row(i + 1)[0], l2 = factor.lower_row(i + 2)[1];
    const double* __restrict x1 = x + (i + 1) * count;
    const double* __restrict x2 = x + (i + 2) * count;
    for (std::size_t s = 0; s < count; ++s) {
      double value = xi[s] * inverse;
      value -= l1 * x1[s];
      value -= l2 * x2[s];
      xi[s] = value;
    }
    return;
  }
  for (std::size_t s = 0; s < count; ++s) xi[s] *= inverse;
  for (std::size_t k = i + 1; k <= std::min(n - 1, i + p); ++k) {
    const double l = factor.lower_row(k)[k - i - 1];
    const double* __restrict xk = x + k * count;
    for (std::size_t s = 0; s < count; ++s) xi[s] -= l * xk[s];
  }
}

/// Row i's predictor and corrector (sampler_kernels.hpp, Advance): the same operations in the same order as the
/// two separate passes they replaced.
[[gnu::always_inline]] inline void advance_row(const Advance& step, std::size_t i) noexcept {
  const std::size_t count = step.count;
  double* __restrict qi = step.q + i * count;
  double* __restrict vi = step.v + i * count;
  const double* __restrict ri = step.r + i * count;
  const double* __restrict bridge_normal = step.bridge_normal;
  const double* __restrict wob = step.wob;
  const double* __restrict tob = step.tob;
  const double half = step.half, quarter = step.quarter;
  const double bi = step.bridge != nullptr ? step.bridge[i] : 0.0;
  const double ga = step.g_axial[i], gt = step.g_torsional[i];
  if (ga == 0.0 && gt == 0.0) {
    for (std::size_t s = 0; s < count; ++s) {
      qi[s] += half * (2.0 * vi[s] + ri[s]) + bi * bridge_normal[s];
      vi[s] += ri[s];
    }
    return;
  }
  for (std::size_t s = 0; s < count; ++s) {
    double position = qi[s], rate = vi[s];
    position += half * (2.0 * rate + ri[s]) + bi * bridge_normal[s];
    rate += ri[s];
    const double response = ga * wob[s] + gt * tob[s];
    rate -= half * response;
    position -= quarter * response;
    qi[s] = position;
    vi[s] = rate;
  }
}

void backward_rows(const banded::SymmetricBandFactor& factor, double* r, std::size_t count, std::size_t begin,
                   std::size_t end) noexcept {
  for (std::size_t i = end; i-- > begin;) backward_row(factor, r, count, i);
}

void backward_rows_and_advance(const banded::SymmetricBandFactor& factor, const Advance& step, std::size_t begin,
                               std::size_t end) noexcept {
  for (std::size_t i = end; i-- > begin;) {
    backward_row(factor, step.r, step.count, i);
    advance_row(step, i);
  }
}

void advance_rows(const Advance& step, std::size_t begin, std::size_t end) noexcept {
  for (std::size_t i = begin; i < end; ++i) advance_row(step, i);
}

// --- the Newton pass ------------------------------------------------------------------------------------------------
// The residual norm hypot(x, y) decides only whether a trial point is accepted (size <= (1 - 1e-4 lambda) norm).
// The lanes take sqrt(x^2 + y^2), within 3 ulp of hypot's value (itself within 1 ulp), and decide where the
// comparison clears a relative margin of 1e-12; a near tie, or a norm outside [1e-140, 1e140] (where x^2 could
// over- or underflow), or a NaN is decided again by std::hypot of the trial point and of the accepted point, as
// the scalar loop did. So every sample takes the scalar loop's decisions, and the values follow from them.
constexpr double norm_low = 1e-140, norm_high = 1e140, tie_low = 1.0 - 1e-12, tie_high = 1.0 + 1e-12;

// Scratch layout (NewtonBlock::scratch, 7 count values).
enum : std::size_t { residual_d = 0, residual_w, scaled_x, scaled_y, size_of, accepted, undecided };

/// Pass 1 for one sample: the residual (eq 5.33 restricted to the bit, the trial forces on the right) and the
/// tentative decision.
[[gnu::always_inline]] inline void residual_sample(const NewtonBlock& b, std::size_t s) noexcept {
  double* scratch = b.scratch;
  const std::size_t n = b.count;
  const double R1 = b.d_try[s] - b.d_pred[s] + b.a_aa * b.W[s] + b.a_at * b.T[s];
  const double R2 = b.w_try[s] - b.w_pred[s] + b.b_ta * b.W[s] + b.b_tt * b.T[s];
  // Residual norm in units of 1 nm and 1 micro-rad/s, the scales the tolerances resolve.
  const double x = R1 * 1e9, y = R2 * 1e6;
  const double size = std::sqrt(x * x + y * y);
  const double bound = (1.0 - 1e-4 * b.lambda[s]) * b.norm[s];
  const double phase = b.phase[s];
  const bool clear = size >= norm_low && size <= norm_high && b.norm[s] >= norm_low && b.norm[s] <= norm_high &&
                     (size < bound * tie_low || size > bound * tie_high);
  scratch[residual_d * n + s] = R1, scratch[residual_w * n + s] = R2;
  scratch[scaled_x * n + s] = x, scratch[scaled_y * n + s] = y, scratch[size_of * n + s] = size;
  scratch[accepted * n + s] = phase == 0.0 || size <= bound ? 1.0 : 0.0;
  scratch[undecided * n + s] = phase == 1.0 && !clear ? 1.0 : 0.0;
}

/// Pass 3 for one sample: accept (and test convergence, else take the Newton direction) or halve the step.
/// Returns true if the step fell below 1e-12.
[[gnu::always_inline]] inline bool update_sample(const NewtonBlock& b, std::size_t s) noexcept {
  if (b.phase[s] == 2.0) return false;
  const double* scratch = b.scratch;
  const std::size_t n = b.count;
  if (scratch[accepted * n + s] != 0.0) {
    const double R1 = scratch[residual_d * n + s], R2 = scratch[residual_w * n + s];
    b.d_acc[s] = b.d_try[s], b.w_acc[s] = b.w_try[s], b.norm[s] = scratch[size_of * n + s];
    b.accepted_x[s] = scratch[scaled_x * n + s], b.accepted_y[s] = scratch[scaled_y * n + s];
    b.wob[s] = b.W[s], b.tob[s] = b.T[s];
    if (std::abs(R1) <= 1e-14 + 1e-12 * std::abs(b.d_try[s]) && std::abs(R2) <= 1e-11 + 1e-12 * std::abs(b.w_try[s])) {
      b.phase[s] = 2.0;
      return false;
    }
    const double slope_w = b.w_try[s] > 0.0 ? b.Tw[s] : 0.0;  // the slip torque is held constant below 0
    const double j11 = 1.0 + b.a_aa * b.Wd[s] + b.a_at * b.Td[s], j12 = b.a_at * slope_w;
    const double j21 = b.b_ta * b.Wd[s] + b.b_tt * b.Td[s], j22 = 1.0 + b.b_tt * slope_w;
    const double det = j11 * j22 - j12 * j21;
    b.dir_d[s] = -(j22 * R1 - j12 * R2) / det;
    b.dir_w[s] = -(j11 * R2 - j21 * R1) / det;
    b.lambda[s] = 1.0;
    b.phase[s] = 1.0;
  } else {
    b.lambda[s] *= 0.5;
    if (b.lambda[s] < 1e-12) return true;
  }
  b.d_try[s] = b.d_acc[s] + b.lambda[s] * b.dir_d[s];
  b.w_try[s] = b.w_acc[s] + b.lambda[s] * b.dir_w[s];
  return false;
}

NewtonPass newton_pass(const NewtonBlock& b) noexcept {
  const std::size_t n = b.count, full = n - n % lanes;
  double* scratch = b.scratch;
  const vector_double zero = {}, one = zero + 1.0, two = zero + 2.0;
  std::size_t s = 0;
  for (; s < full; s += lanes) {  // pass 1 in the lanes: residual_sample's operations
    const vector_double W = load(b.W + s), T = load(b.T + s), lambda = load(b.lambda + s), norm = load(b.norm + s);
    const vector_double R1 = load(b.d_try + s) - load(b.d_pred + s) + b.a_aa * W + b.a_at * T;
    const vector_double R2 = load(b.w_try + s) - load(b.w_pred + s) + b.b_ta * W + b.b_tt * T;
    const vector_double x = R1 * 1e9, y = R2 * 1e6;
    const vector_double size = square_root(x * x + y * y);
    const vector_double bound = (1.0 - 1e-4 * lambda) * norm;
    const vector_double phase = load(b.phase + s);
    const vector_mask clear = (size >= norm_low) & (size <= norm_high) & (norm >= norm_low) & (norm <= norm_high) &
                              ((size < bound * tie_low) | (size > bound * tie_high));
    store(scratch + residual_d * n + s, R1), store(scratch + residual_w * n + s, R2);
    store(scratch + scaled_x * n + s, x), store(scratch + scaled_y * n + s, y), store(scratch + size_of * n + s, size);
    store(scratch + accepted * n + s, ((phase == 0.0) | (size <= bound)) ? one : zero);
    store(scratch + undecided * n + s, ((phase == 1.0) & ~clear) ? one : zero);
  }
  for (; s < n; ++s) residual_sample(b, s);
  // Pass 2: the near ties, decided as the scalar loop did (std::hypot of both points).
  for (s = 0; s < n; ++s)
    if (scratch[undecided * n + s] != 0.0) {
      const double size = std::hypot(scratch[scaled_x * n + s], scratch[scaled_y * n + s]);
      const double norm = std::hypot(b.accepted_x[s], b.accepted_y[s]);
      scratch[accepted * n + s] = size <= (1.0 - 1e-4 * b.lambda[s]) * norm ? 1.0 : 0.0;
    }
  // Pass 3 in the lanes: update_sample's operations, its branches as masks.
  NewtonPass result;
  result.failed = n;
  for (s = 0; s < full; s += lanes) {
    const vector_double phase = load(b.phase + s);
    const vector_mask active = phase != 2.0, accept = active & (load(scratch + accepted * n + s) != 0.0);
    const vector_double R1 = load(scratch + residual_d * n + s), R2 = load(scratch + residual_w * n + s);
    const vector_double d_try = load(b.d_try + s), w_try = load(b.w_try + s);
    const vector_double d_acc = accept ? d_try : load(b.d_acc + s), w_acc = accept ? w_try : load(b.w_acc + s);
    store(b.d_acc + s, d_acc), store(b.w_acc + s, w_acc);
    store(b.norm + s, accept ? load(scratch + size_of * n + s) : load(b.norm + s));
    store(b.accepted_x + s, accept ? load(scratch + scaled_x * n + s) : load(b.accepted_x + s));
    store(b.accepted_y + s, accept ? load(scratch + scaled_y * n + s) : load(b.accepted_y + s));
    const vector_double W = load(b.W + s), T = load(b.T + s);
    store(b.wob + s, accept ? W : load(b.wob + s)), store(b.tob + s, accept ? T : load(b.tob + s));
    const vector_double d_bound = 1e-14 + 1e-12 * (d_try < 0.0 ? -d_try : d_try);
    const vector_double w_bound = 1e-11 + 1e-12 * (w_try < 0.0 ? -w_try : w_try);
    const vector_mask converged = accept & (R1 <= d_bound) & (R1 >= -d_bound) & (R2 <= w_bound) & (R2 >= -w_bound);
    const vector_mask search = accept & ~converged;
    const vector_double Wd = load(b.Wd + s), Td = load(b.Td + s);
    const vector_double slope_w = w_try > 0.0 ? load(b.Tw + s) : zero;
    const vector_double j11 = 1.0 + b.a_aa * Wd + b.a_at * Td, j12 = b.a_at * slope_w;
    const vector_double j21 = b.b_ta * Wd + b.b_tt * Td, j22 = 1.0 + b.b_tt * slope_w;
    const vector_double det = j11 * j22 - j12 * j21;
    const vector_double dir_d = search ? -(j22 * R1 - j12 * R2) / det : load(b.dir_d + s);
    const vector_double dir_w = search ? -(j11 * R2 - j21 * R1) / det : load(b.dir_w + s);
    store(b.dir_d + s, dir_d), store(b.dir_w + s, dir_w);
    const vector_double lambda_old = load(b.lambda + s);
    const vector_mask halve = active & ~accept;
    const vector_double lambda = search ? one : (halve ? lambda_old * 0.5 : lambda_old);
    store(b.lambda + s, lambda);
    store(b.phase + s, converged ? two : (search ? one : phase));
    const vector_mask fell = halve & (lambda < 1e-12);
    const vector_mask move = active & ~converged & ~fell;  // a failed sample keeps its trial point, as in the tail
    store(b.d_try + s, move ? d_acc + lambda * dir_d : d_try);
    store(b.w_try + s, move ? w_acc + lambda * dir_w : w_try);
    if (result.failed == n)
      for (std::size_t k = 0; k < lanes; ++k)
        if (fell[k] != 0) {
          result.failed = s + k;
          break;
        }
  }
  for (; s < n; ++s)
    if (update_sample(b, s) && result.failed == n) result.failed = s;
  result.all_converged = true;
  for (s = 0; s < n; ++s) result.all_converged = result.all_converged && b.phase[s] == 2.0;
  return result;
}

#undef DRILLSIM_PACKED_SQRT
#undef DRILLSIM_PACKED_TYPE
