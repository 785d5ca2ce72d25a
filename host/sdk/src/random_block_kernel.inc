// The vectorised normal generator of drillsim/random_block.hpp, written once with GCC vector extensions and
// included by random_block.cpp once per instruction set through drillsim/isa_copies.inc, with
// DRILLSIM_ISA_LANES 64-bit lanes per vector (2 SSE2, 4 AVX2, 8 AVX-512F), which picks
//   DRILLSIM_MUL32(a, b)  the full 64-bit products of the low 32 bits of each lane (pmuludq),
//   DRILLSIM_SQRT(x)      the correctly rounded square root of each lane.
// Only IEEE additions, multiplications, divisions, square roots and integer operations appear, in one fixed
// order per lane (the file is compiled with -ffp-contract=off), so every width gives the same bits.

typedef std::uint64_t u64v __attribute__((vector_size(8 * DRILLSIM_ISA_LANES)));
typedef double f64v __attribute__((vector_size(8 * DRILLSIM_ISA_LANES)));

#if DRILLSIM_ISA_LANES == 2
#define DRILLSIM_MUL32(a, b) \
  reinterpret_cast<u64v>(_mm_mul_epu32(reinterpret_cast<__m128i>(a), reinterpret_cast<__m128i>(b)))
#define DRILLSIM_SQRT(x) reinterpret_cast<f64v>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)))
#elif DRILLSIM_ISA_LANES == 4
#define DRILLSIM_MUL32(a, b) \
  reinterpret_cast<u64v>(_mm256_mul_epu32(reinterpret_cast<__m256i>(a), reinterpret_cast<__m256i>(b)))
#define DRILLSIM_SQRT(x) reinterpret_cast<f64v>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)))
#else
// The zero-masked forms: GCC 12 warns that the unmasked ones' _mm512_undefined_* passthrough "may be used
// uninitialized" (a false positive, fatal under -Werror); with an all-ones mask both give the same values.
#define DRILLSIM_MUL32(a, b) \
  reinterpret_cast<u64v>(_mm512_maskz_mul_epu32(0xff, reinterpret_cast<__m512i>(a), reinterpret_cast<__m512i>(b)))
#define DRILLSIM_SQRT(x) reinterpret_cast<f64v>(_mm512_maskz_sqrt_pd(0xff, reinterpret_cast<__m512d>(x)))
#endif

inline f64v broadcast(double value) { return f64v{} + value; }
inline u64v broadcast(std::uint64_t value) { return u64v{} + value; }
inline f64v as_double(u64v bits) { return reinterpret_cast<f64v>(bits); }
inline u64v as_bits(f64v value) { return reinterpret_cast<u64v>(value); }

/// open_unit() of drillsim/random.hpp for each lane: (floor(w / 2^12) + 1/2) 2^-52 on (0, 1), exactly, by
/// placing the top 52 bits in the mantissa of a number in [1, 2) (no 64-bit integer conversion in AVX2).
inline f64v open_unit(u64v word) {
  const f64v one_to_two = as_double((word >> 12) | broadcast(std::uint64_t{0x3ff0000000000000}));
  // One subtraction for (one_to_two - 1) + 2^-53: the exact result is a multiple of 2^-53 in (0, 1), so
  // representable, and IEEE subtraction returns it, as the two exact steps did.
  return one_to_two - (1.0 - 0x1.0p-53);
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
  constexpr double s1 = -1.66666666666666324348e-01, s2 = 8.33333333332248946124e-03, s3 = -1.98412698298579493134e-04,
                   s4 = 2.75573137070700676789e-06, s5 = -2.50507602534068634195e-08, s6 = 1.58969099521155010221e-10;
  constexpr double c1 = 4.16666666666666019037e-02, c2 = -1.38888888888741095749e-03, c3 = 2.48015872894767294178e-05,
                   c4 = -2.75573143513906633035e-07, c5 = 2.08757232129817482790e-09, c6 = -1.13596475577881948265e-11;
  // Adding 1.5 2^50 (ulp 1/4) rounds u to the nearest quarter q/4 and leaves q mod 4 in the low mantissa bits:
  // the same rounding as 4u + 1.5 2^52 scaled by 1/4 (rounding commutes with powers of two), without the two
  // multiplications.
  constexpr double round_magic = 0x1.8p50;
  const f64v shifted = u + round_magic;
  const u64v quadrant = as_bits(shifted) & broadcast(std::uint64_t{3});
  const f64v r = u - (shifted - round_magic);  // exact: u and q/4 are multiples of 2^-53, |r| <= 1/8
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
#if DRILLSIM_ISA_LANES == 2
  // SSE2 has no blend: GCC would emulate the select below with twice the operations (4.6 -> 9.3 ns).
  const u64v odd = u64v{} - (quadrant & broadcast(std::uint64_t{1}));  // all ones when q is odd
  const u64v cos_bits = (as_bits(cos_x) & ~odd) | (as_bits(sin_x) & odd);
  const u64v sin_bits = (as_bits(sin_x) & ~odd) | (as_bits(cos_x) & odd);
#else
  // A vector select (one blend), not and/andnot/or: the same bits in fewer operations.
  const auto odd = (quadrant & broadcast(std::uint64_t{1})) != 0;
  const u64v cos_bits = as_bits(odd ? sin_x : cos_x);
  const u64v sin_bits = as_bits(odd ? cos_x : sin_x);
#endif
  cosine = as_double(cos_bits ^ (((quadrant + broadcast(std::uint64_t{1})) & broadcast(std::uint64_t{2})) << 62));
  sine = as_double(sin_bits ^ ((quadrant & broadcast(std::uint64_t{2})) << 62));
}

/// The Philox4x32-10 output of the sample pairs (groups) first_group .. first_group + lanes - 1 at `step`, as the
/// two 64-bit words that box_muller turns into uniforms.
inline void philox_words(const u64v* key0, const u64v* key1, std::uint64_t first_group, std::uint64_t step, u64v& word1,
                         u64v& word2) {
  constexpr std::uint64_t low = 0xffffffff;
  const u64v mask = broadcast(low);
  // Lane l holds group first_group + lane_group[l] (a lane's values depend on its group alone, so the order is
  // free): with this order interleave() is an unpack within each 128-bit half, not a cross-lane permutation.
#if DRILLSIM_ISA_LANES == 2
  const u64v lane_group = {0, 1};
#elif DRILLSIM_ISA_LANES == 4
  const u64v lane_group = {0, 2, 1, 3};
#else
  const u64v lane_group = {0, 4, 1, 5, 2, 6, 3, 7};
#endif
  const u64v group = broadcast(first_group) + lane_group;
  // Philox4x32-10 (Random123's philox4x32round, ten rounds with the key bumped by the Weyl constants).
  u64v c0 = group & mask, c1 = group >> 32, c2 = broadcast(step & low), c3 = broadcast(step >> 32);
  const u64v m0 = broadcast(std::uint64_t{0xD2511F53}), m1 = broadcast(std::uint64_t{0xCD9E8D57});
  // The 32-bit words live in the low halves of the lanes. The high halves of c1 and c3 (a product's high word,
  // not masked off) only reach c0 and c2 through the xors, and c0, c2 are read by the multiplier's low 32 bits
  // and by the final shift left: so no mask is needed inside the rounds, only on the last c1 and c3.
  for (int round = 0; round < 10; ++round) {
    const u64v p0 = DRILLSIM_MUL32(c0, m0), p1 = DRILLSIM_MUL32(c2, m1);
    // The key is xored into the previous low word first, off the multiply-shift chain (xor is associative).
    const u64v n0 = (p1 >> 32) ^ (c1 ^ key0[round]);
    const u64v n2 = (p0 >> 32) ^ (c3 ^ key1[round]);
    c1 = p1;
    c3 = p0;
    c0 = n0;
    c2 = n2;
  }
  word1 = (c0 << 32) | (c1 & mask);
  word2 = (c2 << 32) | (c3 & mask);
}

/// The two normals of each lane from its words: the even sample's in `even`, the odd sample's in `odd`.
inline void box_muller(u64v word1, u64v word2, f64v& even, f64v& odd) {
  const f64v u1 = open_unit(word1), u2 = open_unit(word2);
  const f64v radius = DRILLSIM_SQRT(-2.0 * log_unit(u1));
  f64v cosine, sine;
  cos_sin_two_pi(u2, cosine, sine);
  even = radius * cosine;
  odd = radius * sine;
}

/// The normals of the groups first_group .. first_group + lanes - 1 at `step` (the lanes in lane_group's order).
inline void normal_pairs(const u64v* key0, const u64v* key1, std::uint64_t first_group, std::uint64_t step, f64v& even,
                         f64v& odd) {
  u64v word1, word2;
  philox_words(key0, key1, first_group, step, word1, word2);
  box_muller(word1, word2, even, odd);
}

/// The samples 2g, 2g + 1 of the lanes in sample order (groups placed by lane_group in philox_words): the even
/// lanes' pairs (even[0], odd[0], even[2], odd[2], ...) in low, the odd lanes' in high.
inline void interleave(f64v even, f64v odd, f64v& low, f64v& high) {
#if DRILLSIM_ISA_LANES == 2
  low = __builtin_shuffle(even, odd, u64v{0, 2});
  high = __builtin_shuffle(even, odd, u64v{1, 3});
#elif DRILLSIM_ISA_LANES == 4
  low = __builtin_shuffle(even, odd, u64v{0, 4, 2, 6});
  high = __builtin_shuffle(even, odd, u64v{1, 5, 3, 7});
#else
  low = __builtin_shuffle(even, odd, u64v{0, 8, 2, 10, 4, 12, 6, 14});
  high = __builtin_shuffle(even, odd, u64v{1, 9, 3, 11, 5, 13, 7, 15});
#endif
}

/// Samples [first_sample, first_sample + count) into out (see fill_standard_normals).
inline void fill(const std::uint32_t* key0, const std::uint32_t* key1, std::uint64_t first_sample, std::uint64_t step,
                 std::size_t count, double* out) {
  const std::uint64_t end = first_sample + count;
  u64v k0[10], k1[10];  // the round keys in every lane, once per call
  for (int round = 0; round < 10; ++round) {
    k0[round] = broadcast(std::uint64_t{key0[round]});
    k1[round] = broadcast(std::uint64_t{key1[round]});
  }
  // One vector of pairs, storing only the samples inside [first_sample, end) (any vector, used at the edges).
  const auto one_vector = [&](std::uint64_t group) {
    f64v even, odd, low, high;
    normal_pairs(k0, k1, group, step, even, odd);
    interleave(even, odd, low, high);
    alignas(64) double ordered[2 * lanes];
    std::memcpy(ordered, &low, sizeof low);
    std::memcpy(ordered + lanes, &high, sizeof high);
    for (std::size_t l = 0; l < 2 * lanes; ++l) {
      const std::uint64_t sample = 2 * group + l;
      if (sample >= first_sample && sample < end) out[sample - first_sample] = ordered[l];
    }
  };
  std::uint64_t group = first_sample / 2;
  if (2 * group < first_sample) one_vector(group), group += lanes;  // an odd first sample: its pair straddles
  // Several vectors of pairs per iteration while all lie inside the block: their dependency chains (ten Philox
  // rounds, then log, division and square root) are independent, and with -fschedule-insns (host/CMakeLists.txt)
  // GCC interleaves them, so the CPU overlaps them.
  // Four vectors: 1.15 ns per normal on AVX-512 against 1.64 with two and 2.5 with one; eight gain 10 % on AVX-512
  // but lose 12-15 % on AVX2 and SSE2, whose 16 registers then spill (AVX2 since normals15: 3 2.4, 5 2.2, 4 2.1 ns).
  constexpr std::size_t batch = 4;
  const auto store = [&](std::uint64_t at, const f64v* even, const f64v* odd) {
    double* to = out + (2 * at - first_sample);
    for (std::size_t b = 0; b < batch; ++b) {
      f64v low, high;
      interleave(even[b], odd[b], low, high);
      std::memcpy(to + 2 * b * lanes, &low, sizeof low);  // unaligned vector stores: a block may start anywhere
      std::memcpy(to + (2 * b + 1) * lanes, &high, sizeof high);
    }
  };
  // AVX-512 (32 registers): software-pipelined, the next batch's Philox rounds in the same basic block as this
  // batch's Box-Muller, so the scheduler overlaps the two chains: 1.10 -> 0.92 ns per normal. With 16 registers
  // the extra live words spill: AVX2 2.10 -> 2.19 ns, SSE2 4.6 -> 5.1 ns, so those keep the plain loop.
  constexpr bool pipelined = lanes == 8;
  if (!pipelined) {
    for (; 2 * (group + batch * lanes) <= end; group += batch * lanes) {
      f64v even[batch], odd[batch];
#pragma GCC unroll 4
      for (std::size_t b = 0; b < batch; ++b) normal_pairs(k0, k1, group + b * lanes, step, even[b], odd[b]);
      store(group, even, odd);
    }
  } else if (2 * (group + batch * lanes) <= end) {
    u64v word1[batch], word2[batch];
#pragma GCC unroll 4
    for (std::size_t b = 0; b < batch; ++b) philox_words(k0, k1, group + b * lanes, step, word1[b], word2[b]);
    for (; 2 * (group + 2 * batch * lanes) <= end; group += batch * lanes) {
      f64v even[batch], odd[batch];
#pragma GCC unroll 4
      for (std::size_t b = 0; b < batch; ++b) {
        box_muller(word1[b], word2[b], even[b], odd[b]);
        philox_words(k0, k1, group + (batch + b) * lanes, step, word1[b], word2[b]);
      }
      store(group, even, odd);
    }
    f64v even[batch], odd[batch];
#pragma GCC unroll 4
    for (std::size_t b = 0; b < batch; ++b) box_muller(word1[b], word2[b], even[b], odd[b]);
    store(group, even, odd);
    group += batch * lanes;
  }
  for (; 2 * group < end; group += lanes) one_vector(group);
}

#undef DRILLSIM_MUL32
#undef DRILLSIM_SQRT
