// The vectorised normal generator of drillsim/random_block.hpp, written once with GCC vector extensions and
// included by random_block.cpp once per instruction set, inside that set's namespace and `#pragma GCC target`,
// after defining
//   DRILLSIM_LANES        64-bit lanes of a vector (2 SSE2, 4 AVX2, 8 AVX-512F),
//   DRILLSIM_MUL32(a, b)  the full 64-bit products of the low 32 bits of each lane (pmuludq),
//   DRILLSIM_SQRT(x)      the correctly rounded square root of each lane.
// Only IEEE additions, multiplications, divisions, square roots and integer operations appear, in one fixed
// order per lane (the file is compiled with -ffp-contract=off), so every width gives the same bits.

typedef std::uint64_t u64v __attribute__((vector_size(8 * DRILLSIM_LANES)));
typedef double f64v __attribute__((vector_size(8 * DRILLSIM_LANES)));
constexpr std::size_t lanes = DRILLSIM_LANES;

inline f64v broadcast(double value) { return f64v{} + value; }
inline u64v broadcast(std::uint64_t value) { return u64v{} + value; }
inline f64v as_double(u64v bits) { return reinterpret_cast<f64v>(bits); }
inline u64v as_bits(f64v value) { return reinterpret_cast<u64v>(value); }

/// open_unit() of drillsim/random.hpp for each lane: (floor(w / 2^12) + 1/2) 2^-52 on (0, 1), exactly, by
/// placing the top 52 bits in the mantissa of a number in [1, 2) (no 64-bit integer conversion in AVX2).
inline f64v open_unit(u64v word) {
  const f64v one_to_two = as_double((word >> 12) | broadcast(std::uint64_t{0x3ff0000000000000}));
  return (one_to_two - 1.0) + 0x1.0p-53;  // both steps exact
}

/// Natural logarithm of x in [2^-1022, 1] (fdlibm e_log.c as in musl's log.c: x = 2^k (1 + f) with
/// sqrt(2)/2 <= 1 + f < sqrt(2), ln(1 + f) = 2s + s R(s^2), s = f / (2 + f); error below 1 ulp).
inline f64v log_unit(f64v x) {
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  constexpr double lg1 = 6.666666666666735130e-01, lg2 = 3.999999999940941908e-01, lg3 = 2.857142874366239149e-01,
                   lg4 = 2.222219843214978396e-01, lg5 = 1.818357216161805012e-01, lg6 = 1.531383769920937332e-01,
                   lg7 = 1.479819860511658591e-01;
  u64v bits = as_bits(x) + broadcast(std::uint64_t{0x3ff00000 - 0x3fe6a09e} << 32);
  const u64v biased_k = bits >> 52;  // k + 1023, from 970 to 1023 here
  bits = (bits & broadcast(std::uint64_t{0x000fffffffffffff})) + broadcast(std::uint64_t{0x3fe6a09e} << 32);
  const f64v f = as_double(bits) - 1.0;
  // k as a double without an integer conversion: 2^52 + (k + 1023) has k + 1023 in its mantissa.
  const f64v dk = as_double(biased_k | broadcast(std::uint64_t{0x4330000000000000})) - (0x1.0p52 + 1023.0);
  const f64v hfsq = 0.5 * f * f;
  const f64v s = f / (2.0 + f);
  const f64v z = s * s;
  const f64v w = z * z;
  const f64v t1 = w * (lg2 + w * (lg4 + w * lg6));
  const f64v t2 = z * (lg1 + w * (lg3 + w * (lg5 + w * lg7)));
  const f64v r = t2 + t1;
  return s * (hfsq + r) + dk * ln2_lo - hfsq + f + dk * ln2_hi;
}

/// cos(2 pi u) and sin(2 pi u) for u in (0, 1): u = q/4 + r with |r| <= 1/8 (exact), x = 2 pi r in
/// [-pi/4, pi/4], fdlibm's k_cos.c and k_sin.c polynomials (error below 1 ulp), then the quadrant q.
inline void cos_sin_two_pi(f64v u, f64v& cosine, f64v& sine) {
  constexpr double two_pi = 6.283185307179586476925286766559;
  constexpr double s1 = -1.66666666666666324348e-01, s2 = 8.33333333332248946124e-03,
                   s3 = -1.98412698298579493134e-04, s4 = 2.75573137070700676789e-06,
                   s5 = -2.50507602534068634195e-08, s6 = 1.58969099521155010221e-10;
  constexpr double c1 = 4.16666666666666019037e-02, c2 = -1.38888888888741095749e-03,
                   c3 = 2.48015872894767294178e-05, c4 = -2.75573143513906633035e-07,
                   c5 = 2.08757232129817482790e-09, c6 = -1.13596475577881948265e-11;
  constexpr double round_magic = 0x1.8p52;  // adding it rounds 4u (< 4) to an integer in the low mantissa bits
  const f64v shifted = 4.0 * u + round_magic;
  const u64v quadrant = as_bits(shifted) & broadcast(std::uint64_t{3});
  const f64v r = u - 0.25 * (shifted - round_magic);  // exact: u and q/4 are multiples of 2^-53, |r| <= 1/8
  const f64v x = two_pi * r;
  const f64v z = x * x;
  // k_sin.c with y = 0.
  const f64v v = z * x;
  const f64v sr = s2 + z * (s3 + z * (s4 + z * (s5 + z * s6)));
  const f64v sin_x = x + v * (s1 + z * sr);
  // k_cos.c with y = 0: 1 - z/2 split so that its rounding error is added back.
  const f64v z2 = z * z;
  const f64v cr = z * (c1 + z * (c2 + z * c3)) + z2 * z2 * (c4 + z * (c5 + z * c6));
  const f64v hz = 0.5 * z;
  const f64v one_minus = 1.0 - hz;
  const f64v cos_x = one_minus + (((1.0 - one_minus) - hz) + z * cr);
  // Quadrant q: (cos, sin)(q pi/2 + x) = (cos x, sin x), (-sin x, cos x), (-cos x, -sin x), (sin x, -cos x).
  const u64v odd = u64v{} - (quadrant & broadcast(std::uint64_t{1}));  // all ones when q is odd
  const u64v cos_bits = (as_bits(cos_x) & ~odd) | (as_bits(sin_x) & odd);
  const u64v sin_bits = (as_bits(sin_x) & ~odd) | (as_bits(cos_x) & odd);
  cosine = as_double(cos_bits ^ (((quadrant + broadcast(std::uint64_t{1})) & broadcast(std::uint64_t{2})) << 62));
  sine = as_double(sin_bits ^ ((quadrant & broadcast(std::uint64_t{2})) << 62));
}

/// The normals of the sample pairs (groups) first_group .. first_group + lanes - 1 at `step`: the even
/// samples' values to even_out[0..lanes), the odd samples' to odd_out[0..lanes).
inline void normal_pairs(const u64v* key0, const u64v* key1, std::uint64_t first_group, std::uint64_t step,
                         double* even_out, double* odd_out) {
  constexpr std::uint64_t low = 0xffffffff;
  const u64v mask = broadcast(low);
  u64v group;
  for (std::size_t l = 0; l < lanes; ++l) group[l] = first_group + l;
  // Philox4x32-10 (Random123's philox4x32round, ten rounds with the key bumped by the Weyl constants).
  u64v c0 = group & mask, c1 = group >> 32, c2 = broadcast(step & low), c3 = broadcast(step >> 32);
  const u64v m0 = broadcast(std::uint64_t{0xD2511F53}), m1 = broadcast(std::uint64_t{0xCD9E8D57});
  for (int round = 0; round < 10; ++round) {
    const u64v p0 = DRILLSIM_MUL32(c0, m0), p1 = DRILLSIM_MUL32(c2, m1);
    const u64v n0 = (p1 >> 32) ^ c1 ^ key0[round];
    const u64v n2 = (p0 >> 32) ^ c3 ^ key1[round];
    c1 = p1 & mask;
    c3 = p0 & mask;
    c0 = n0;
    c2 = n2;
  }
  const f64v u1 = open_unit((c0 << 32) | c1), u2 = open_unit((c2 << 32) | c3);
  const f64v radius = DRILLSIM_SQRT(-2.0 * log_unit(u1));
  f64v cosine, sine;
  cos_sin_two_pi(u2, cosine, sine);
  const f64v even = radius * cosine, odd = radius * sine;
  for (std::size_t l = 0; l < lanes; ++l) {
    even_out[l] = even[l];
    odd_out[l] = odd[l];
  }
}

/// Samples [first_sample, first_sample + count) into out (see fill_standard_normals).
inline void fill(const std::uint32_t* key0, const std::uint32_t* key1, std::uint64_t first_sample, std::uint64_t step,
                 std::size_t count, double* out) {
  const std::uint64_t end = first_sample + count;
  alignas(64) double even[lanes], odd[lanes];
  u64v k0[10], k1[10];  // the round keys in every lane, once per call
  for (int round = 0; round < 10; ++round) {
    k0[round] = broadcast(std::uint64_t{key0[round]});
    k1[round] = broadcast(std::uint64_t{key1[round]});
  }
  for (std::uint64_t group = first_sample / 2; 2 * group < end; group += lanes) {
    normal_pairs(k0, k1, group, step, even, odd);
    const std::uint64_t begin_sample = 2 * group;
    if (begin_sample >= first_sample && begin_sample + 2 * lanes <= end) {
      double* to = out + (begin_sample - first_sample);
      for (std::size_t l = 0; l < lanes; ++l) {
        to[2 * l] = even[l];
        to[2 * l + 1] = odd[l];
      }
      continue;
    }
    // The block's first or last vector: only the samples inside [first_sample, end).
    for (std::size_t l = 0; l < 2 * lanes; ++l) {
      const std::uint64_t sample = begin_sample + l;
      // Subscript the named vectors, not a conditional's temporary: GCC 12 at -O1 with UBSan read that temporary
      // out of bounds (garbage index), so the block's edge samples changed with the block layout.
      if (sample >= first_sample && sample < end) out[sample - first_sample] = l % 2 == 0 ? even[l / 2] : odd[l / 2];
    }
  }
}
