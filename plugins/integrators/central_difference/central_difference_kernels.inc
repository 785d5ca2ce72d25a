// The kernels of central_difference.cpp, compiled there once per instruction-set level (drillsim/isa_copies.inc):
// the backward sweep fused with the update, and the register sweeps of the tridiagonal string. The file is
// compiled without contraction, so every level gives the same bits.

/// Backward sweep fused with the update d_{k+1} = d_k + x, q_{k+1} = q_k + d_{k+1}.
[[gnu::flatten]] void backward_and_update(const banded::SymmetricBandFactor& factor, double* x, const double* d_old,
                                          double* d, double* q, std::size_t count) noexcept {
  banded::backward_rows(factor, x, count, [&](std::size_t i) {
    const double* __restrict old = d_old + i * count;
    const double* __restrict xi = x + i * count;
    double* __restrict di = d + i * count;
    double* __restrict qi = q + i * count;
    for (std::size_t s = 0; s < count; ++s) {
      di[s] = old[s] + xi[s];
      qi[s] += di[s];
    }
  });
}

// The tridiagonal string (half bandwidth 1) with the bit as its only interface, the last DOF: the step's two
// sweeps with a vector of samples held in registers through the sweep over the DOFs. The row-by-row passes
// (banded::combine_forward, backward_and_update) reload the three neighbouring rows of d and q and the previous
// row of x from memory for every row; here each row of d and q is loaded once and x_{i-1} (forward) or x_{i+1}
// (backward) stays in a register. The same operations in the same order as those passes, rows 0 and n - 1
// without the terms outside the matrix as there, so the same bits (the file is compiled without contraction).
// The helpers below are always inlined into the sweeps, so no vector crosses a call and the ABI warning
// about vector arguments without AVX (silenced to the end of the file, where the templates are instantiated)
// does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
template <std::size_t W>
struct LanesOf {
  typedef double type __attribute__((vector_size(W * sizeof(double))));
};
template <std::size_t W>
using Lanes = typename LanesOf<W>::type;

template <std::size_t W>
[[gnu::always_inline]] inline Lanes<W> load_lanes(const double* p) noexcept {
  Lanes<W> v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
template <std::size_t W>
[[gnu::always_inline]] inline void store_lanes(double* p, Lanes<W> v) noexcept {
  std::memcpy(p, &v, sizeof(v));
}

/// predict(): x = -dt C d - dt^2 K q + dt^2 f, x <- L^-1 x, and the bit's free velocity, lock speed and
/// acceleration from x_{n-1} / D_{n-1}, for G groups of W samples from s (the groups' recurrences are
/// independent: interleaved, one hides the other's latency).
template <std::size_t W, std::size_t G>
[[gnu::always_inline]] inline void tridiagonal_predict_lanes(const TridiagonalStep& t, const double* f, const double* d,
                                                             const double* q, double* x, double* velocity, double* lock,
                                                             double* acceleration, std::size_t s) noexcept {
  using V = Lanes<W>;
  const std::size_t n = t.n, c = t.count;
  V d_before[G], q_before[G], d_here[G], q_here[G], d_next[G], q_next[G], acc[G];
#pragma GCC unroll 4
  for (std::size_t g = 0; g < G; ++g) {
    const std::size_t o = s + g * W;
    d_here[g] = load_lanes<W>(d + o), q_here[g] = load_lanes<W>(q + o);
    d_next[g] = load_lanes<W>(d + c + o), q_next[g] = load_lanes<W>(q + c + o);
    acc[g] = V{} + (f != nullptr ? f[0] : 0.0);
    acc[g] += t.a[1] * d_here[g] + t.b[1] * q_here[g];
    acc[g] += t.a[2] * d_next[g] + t.b[2] * q_next[g];
    store_lanes<W>(x + o, acc[g]);
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double* a = t.a + 3 * i;
    const double* b = t.b + 3 * i;
    const double l = t.lower[i], li = f != nullptr ? f[i] : 0.0;
#pragma GCC unroll 4
    for (std::size_t g = 0; g < G; ++g) {
      const std::size_t o = s + g * W;
      d_before[g] = d_here[g], q_before[g] = q_here[g];
      d_here[g] = d_next[g], q_here[g] = q_next[g];
      d_next[g] = load_lanes<W>(d + (i + 1) * c + o), q_next[g] = load_lanes<W>(q + (i + 1) * c + o);
      V next = V{} + li;
      next += a[0] * d_before[g] + b[0] * q_before[g];
      next += a[1] * d_here[g] + b[1] * q_here[g];
      next += a[2] * d_next[g] + b[2] * q_next[g];
      next -= l * acc[g];
      acc[g] = next;
      store_lanes<W>(x + i * c + o, next);
    }
  }
  const std::size_t i = n - 1;
  const double* a = t.a + 3 * i;
  const double* b = t.b + 3 * i;
  const double half_inverse = 0.5 / t.dt, inverse = 1.0 / t.dt;
#pragma GCC unroll 4
  for (std::size_t g = 0; g < G; ++g) {
    const std::size_t o = s + g * W;
    V next = V{} + (f != nullptr ? f[i] : 0.0);
    next += a[0] * d_here[g] + b[0] * q_here[g];
    next += a[1] * d_next[g] + b[1] * q_next[g];
    next -= t.lower[i] * acc[g];
    store_lanes<W>(x + i * c + o, next);
    const V last = next * t.inverse_pivot[i];
    store_lanes<W>(velocity + o, (2.0 * d_next[g] + last) * half_inverse);
    store_lanes<W>(lock + o, (d_next[g] + last) * inverse);
    store_lanes<W>(acceleration + o, last * inverse * inverse);
  }
}

/// complete(): the bit force into the last row (dt^2 g), the backward sweep x <- L^-T D^-1 x, and the update
/// d_{k+1} = d_k + x, q_{k+1} = q_k + d_{k+1} (into q_next: no output is an input, so a group of samples
/// can be computed twice), for G groups of W samples from s.
template <std::size_t W, std::size_t G>
[[gnu::always_inline]] inline void tridiagonal_complete_lanes(const TridiagonalStep& t, const double* forces,
                                                              const double* x, const double* d_old, double* d,
                                                              const double* q, double* q_next, std::size_t s) noexcept {
  using V = Lanes<W>;
  const std::size_t n = t.n, c = t.count;
  V next[G];
  std::size_t i = n - 1;
  const double pivot_inverse = t.inverse_pivot[i];
#pragma GCC unroll 4
  for (std::size_t g = 0; g < G; ++g) {
    const std::size_t o = s + g * W;
    V y = load_lanes<W>(x + i * c + o);
    if (forces != nullptr) y += (t.dt * t.dt) * load_lanes<W>(forces + o);
    next[g] = y * pivot_inverse;
    const V di = load_lanes<W>(d_old + i * c + o) + next[g];
    store_lanes<W>(d + i * c + o, di);
    store_lanes<W>(q_next + i * c + o, load_lanes<W>(q + i * c + o) + di);
  }
  while (i-- > 0) {
    const double inverse = t.inverse_pivot[i], l = t.lower[i + 1];
#pragma GCC unroll 4
    for (std::size_t g = 0; g < G; ++g) {
      const std::size_t o = s + g * W;
      next[g] = load_lanes<W>(x + i * c + o) * inverse - l * next[g];
      const V di = load_lanes<W>(d_old + i * c + o) + next[g];
      store_lanes<W>(d + i * c + o, di);
      store_lanes<W>(q_next + i * c + o, load_lanes<W>(q + i * c + o) + di);
    }
  }
}


// The sweeps run the lane kernels over the samples: `interleaved` groups of 8 (independent recurrences in one
// pass over the DOFs: a single group is latency-bound), then single groups of 8, and a remainder as the last 8
// samples again (overlapping the group before: every output is a function of inputs the kernel does not write,
// so the overlap rewrites the same bits), never a scalar tail (its 30-row recurrence costs as much as a group of
// 8). Blocks of fewer than 8 samples run one sample at a time.
constexpr std::size_t interleaved = 4;

void tridiagonal_predict_all(const TridiagonalStep& t, const double* f, const double* d, const double* q, double* x,
                             double* velocity, double* lock, double* acceleration) noexcept {
  const std::size_t count = t.count;
  std::size_t s = 0;
  if (count < 8) {
    for (; s < count; ++s) tridiagonal_predict_lanes<1, 1>(t, f, d, q, x, velocity, lock, acceleration, s);
    return;
  }
  for (; s + 8 * interleaved <= count; s += 8 * interleaved)
    tridiagonal_predict_lanes<8, interleaved>(t, f, d, q, x, velocity, lock, acceleration, s);
  for (; s + 8 <= count; s += 8) tridiagonal_predict_lanes<8, 1>(t, f, d, q, x, velocity, lock, acceleration, s);
  if (s < count) tridiagonal_predict_lanes<8, 1>(t, f, d, q, x, velocity, lock, acceleration, count - 8);
}

void tridiagonal_complete_all(const TridiagonalStep& t, const double* forces, const double* x, const double* d_old,
                              double* d, const double* q, double* q_next) noexcept {
  const std::size_t count = t.count;
  std::size_t s = 0;
  if (count < 8) {
    for (; s < count; ++s) tridiagonal_complete_lanes<1, 1>(t, forces, x, d_old, d, q, q_next, s);
    return;
  }
  for (; s + 8 * interleaved <= count; s += 8 * interleaved)
    tridiagonal_complete_lanes<8, interleaved>(t, forces, x, d_old, d, q, q_next, s);
  for (; s + 8 <= count; s += 8) tridiagonal_complete_lanes<8, 1>(t, forces, x, d_old, d, q, q_next, s);
  if (s < count) tridiagonal_complete_lanes<8, 1>(t, forces, x, d_old, d, q, q_next, count - 8);
}

#pragma GCC diagnostic pop
