// The axial-torsional Monte Carlo's kernels (engines/axial_torsional/sampler_kernels.inc, one copy per instruction
// set) give the same bits at every level this CPU has: the whole sampler on the seed's string with the bit in stick
// and slip, and the Newton pass alone on made-up blocks whose acceptance tests sit on near ties, against the
// scalar loop it replaced (std::hypot of the residual). sampler_kernels.cpp is compiled with -ffp-contract=off;
// built with contraction, the AVX2 and AVX-512F copies fuse multiplies and adds (FMA) that the baseline copy cannot,
// and the whole-sampler comparison fails. Fewer than two levels on this CPU leave only the Newton pass's check
// against the scalar loop.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <drillsim/random_block.hpp>
#include <memory>
#include <vector>

#include "engines/axial_torsional/bit_system.hpp"
#include "engines/axial_torsional/newmark_sampler.hpp"
#include "engines/axial_torsional/newmark_step.hpp"
#include "engines/axial_torsional/sampler_kernels.hpp"
#include "engines/axial_torsional/study.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::at;

std::vector<SimdLevel> supported_levels() {
  std::vector<SimdLevel> levels;
  for (SimdLevel level : {SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512})
    if (simd_level_supported(level)) levels.push_back(level);
  return levels;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("axial-torsional Monte Carlo: the same bits at every instruction-set level", "[at]") {
  // The seed's string (section 5.6.1) turning slowly under a strong axial noise, so that within 0.06 s some of
  // the 13 samples stick and some do not; 13 samples fill no copy's lanes exactly (8, 4, 2: the tails run too).
  auto model =
      test::make_plugin<ElementModel>("axial_torsional_bar", {{"hook_load_factor", 0.807}, {"rotary_speed", 0.3}});
  auto law = test::make_plugin<BitRockLaw>("drag_bit");
  auto friction = test::make_plugin<FrictionLaw>(
      "exponential", {{"static_coefficient", 0.30}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  auto noise = test::make_plugin<RandomInput>("white_noise", {{"S0", 1e8}});
  BitSystem system;
  REQUIRE(make_bit_system(*model, *law, friction.get(), system));
  StaticState initial;
  REQUIRE(solve_static_state(system, {}, initial));
  const double dt = 2e-4;
  const NewmarkStep step(system.mass, system.damping, system.stiffness, system.half_bandwidth, dt);
  SamplerSettings settings;
  settings.steps = 300;
  settings.record_steps = {100, 200, 300};
  settings.excitation = noise.get();
  settings.noise_dof = system.bit_axial;
  settings.noise = noise_intensity(*noise, dt);
  settings.seed = 20170406, settings.noise_stream = 2, settings.bridge_stream = 3;
  const std::size_t samples = 13;
  settings.block = samples;

  std::vector<std::vector<double>> outputs;
  const std::vector<SimdLevel> levels = supported_levels();
  for (SimdLevel level : levels) {
    settings.simd_level = level;
    const NewmarkSampler sampler(system, step, initial, settings);
    std::vector<double> out(samples * sampler.values_per_sample());
    REQUIRE(sampler.run(0, samples, out.data()));
    outputs.push_back(std::move(out));
  }
  // The run exercises both branches of the bit: stuck steps in some samples, none in others.
  const std::size_t values = 2 * settings.record_steps.size() + summary_size;
  std::size_t sticking = 0;
  for (std::size_t s = 0; s < samples; ++s) sticking += outputs[0][s * values + 6 + stuck_steps] > 0.0 ? 1 : 0;
  CAPTURE(sticking);
  CHECK(sticking > 0);
  CHECK(sticking < samples);
  for (std::size_t k = 1; k < levels.size(); ++k) {
    CAPTURE(simd_level_name(levels[k]));
    CHECK(same_bits(outputs[k], outputs[0]));
  }
}

namespace {

/// The scalar loop newton_pass replaced (newmark_sampler.cpp before it), for one sample: the reference.
struct ScalarNewton {
  double d_try, w_try, d_acc, w_acc, norm, dir_d, dir_w, lambda, wob, tob;
  int state;
};

bool scalar_newton(ScalarNewton& x, double d_pred, double w_pred, double W, double T, double Wd, double Td, double Tw,
                   double a_aa, double a_at, double b_ta, double b_tt) {
  if (x.state == 2) return false;
  const double R1 = x.d_try - d_pred + a_aa * W + a_at * T;
  const double R2 = x.w_try - w_pred + b_ta * W + b_tt * T;
  const double size = std::hypot(R1 * 1e9, R2 * 1e6);
  if (x.state == 0 || size <= (1.0 - 1e-4 * x.lambda) * x.norm) {
    x.d_acc = x.d_try, x.w_acc = x.w_try, x.norm = size;
    x.wob = W, x.tob = T;
    if (std::abs(R1) <= 1e-14 + 1e-12 * std::abs(x.d_try) && std::abs(R2) <= 1e-11 + 1e-12 * std::abs(x.w_try)) {
      x.state = 2;
      return false;
    }
    const double slope_w = x.w_try > 0.0 ? Tw : 0.0;
    const double j11 = 1.0 + a_aa * Wd + a_at * Td, j12 = a_at * slope_w;
    const double j21 = b_ta * Wd + b_tt * Td, j22 = 1.0 + b_tt * slope_w;
    const double det = j11 * j22 - j12 * j21;
    x.dir_d = -(j22 * R1 - j12 * R2) / det;
    x.dir_w = -(j11 * R2 - j21 * R1) / det;
    x.lambda = 1.0;
    x.state = 1;
  } else {
    x.lambda *= 0.5;
    if (x.lambda < 1e-12) return true;
  }
  x.d_try = x.d_acc + x.lambda * x.dir_d;
  x.w_try = x.w_acc + x.lambda * x.dir_w;
  return false;
}

}  // namespace

TEST_CASE("axial-torsional Newton pass: the scalar loop's decisions at every level, near ties included", "[at]") {
  // 37 samples (no copy's lanes fill it): phases 0, 1 and 2; in phase 1 the accepted point's norm is set so that
  // the trial's norm lies at, just below or just above the acceptance bound (within 1e-16 to 1e-10 relative), or
  // far from it; a few residuals are tiny (below the lanes' 1e-140 range) or huge, or NaN.
  const std::size_t n = 37;
  const double a_aa = 3e-9, a_at = 0.0, b_ta = 0.0, b_tt = 2e-4;
  std::uint64_t seed = 12345;
  const auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;  // [0, 1)
  };
  std::vector<double> d_pred(n), w_pred(n), W(n), T(n), Wd(n), Td(n), Tw(n);
  std::vector<ScalarNewton> start(n);
  for (std::size_t s = 0; s < n; ++s) {
    d_pred[s] = 1e-3 * uniform(), w_pred[s] = 2.0 * uniform() - 0.5;
    W[s] = 1e5 * (1.0 + uniform()), T[s] = 1e4 * (1.0 + uniform());
    Wd[s] = 1e8 * uniform(), Td[s] = 1e7 * uniform(), Tw[s] = -1e3 * uniform();
    ScalarNewton& x = start[s];
    x.d_try = d_pred[s] - a_aa * W[s] + 1e-9 * (uniform() - 0.5);
    x.w_try = w_pred[s] - b_tt * T[s] + 1e-6 * (uniform() - 0.5);
    x.d_acc = x.d_try * 0.9, x.w_acc = x.w_try * 0.9, x.dir_d = 1e-10, x.dir_w = 1e-7;
    x.lambda = s % 5 == 0 ? 1.0 : std::ldexp(1.0, -static_cast<int>(s));
    x.wob = W[s], x.tob = T[s];
    x.state = s % 7 == 0 ? 0 : (s % 11 == 0 ? 2 : 1);
    x.norm = 0.0;
    if (s == 3) x.d_try = d_pred[s] - a_aa * W[s];  // residual exactly zero in d
    if (s == 4) x.d_try = std::nan("");
    if (s == 32) x.lambda = std::ldexp(1.0, -39);  // rejected below: the step falls under 1e-12, a failure
    if (s == 6) x.w_try = w_pred[s] - b_tt * T[s], x.d_try = d_pred[s] - a_aa * W[s] + 1e-160;  // tiny
  }
  // The accepted point's residual (x, y) in the lanes' storage and its norm: the trial's exact norm divided by the
  // bound's factor, nudged by a relative offset from the list.
  const double offsets[] = {0.0, 1e-16, -1e-16, 3e-16, -3e-16, 1e-13, -1e-13, 1e-10, -1e-10, 0.5, -0.5};
  std::vector<double> accepted_x(n), accepted_y(n);
  for (std::size_t s = 0; s < n; ++s) {
    ScalarNewton& x = start[s];
    const double R1 = x.d_try - d_pred[s] + a_aa * W[s] + a_at * T[s];
    const double R2 = x.w_try - w_pred[s] + b_ta * W[s] + b_tt * T[s];
    const double size = std::hypot(R1 * 1e9, R2 * 1e6);
    const double target = size / (1.0 - 1e-4 * x.lambda) * (1.0 + offsets[s % 11]);
    // An accepted residual with that norm: (target, 0) scaled by a rotation, so hypot(x, y) is target to rounding.
    const double angle = 6.283185307179586 * uniform();
    accepted_x[s] = target * std::cos(angle), accepted_y[s] = target * std::sin(angle);
    x.norm = std::hypot(accepted_x[s], accepted_y[s]);
    if (s == 8) accepted_x[s] = 1e200, accepted_y[s] = 0.0, x.norm = 1e200;  // huge: outside the lanes' range
  }
  // The reference: the scalar loop, twice (the second pass sees the first's accepted points).
  std::vector<ScalarNewton> expected = start;
  std::size_t expected_failed[2] = {n, n};
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t s = 0; s < n; ++s)
      if (scalar_newton(expected[s], d_pred[s], w_pred[s], W[s], T[s], Wd[s], Td[s], Tw[s], a_aa, a_at, b_ta, b_tt) &&
          expected_failed[pass] == n)
        expected_failed[pass] = s;
  std::size_t ties = 0;
  for (SimdLevel level : supported_levels()) {
    CAPTURE(simd_level_name(level));
    std::vector<double> d_try(n), w_try(n), d_acc(n), w_acc(n), norm(n),
        ax = accepted_x, ay = accepted_y, dir_d(n), dir_w(n), lambda(n), wob(n), tob(n), phase(n), scratch(7 * n);
    for (std::size_t s = 0; s < n; ++s) {
      const ScalarNewton& x = start[s];
      d_try[s] = x.d_try, w_try[s] = x.w_try, d_acc[s] = x.d_acc, w_acc[s] = x.w_acc, norm[s] = x.norm;
      dir_d[s] = x.dir_d, dir_w[s] = x.dir_w, lambda[s] = x.lambda, wob[s] = x.wob, tob[s] = x.tob;
      phase[s] = static_cast<double>(x.state);
    }
    kernels::NewtonBlock block;
    block.count = n;
    block.a_aa = a_aa, block.a_at = a_at, block.b_ta = b_ta, block.b_tt = b_tt;
    block.d_pred = d_pred.data(), block.w_pred = w_pred.data(), block.W = W.data(), block.T = T.data();
    block.Wd = Wd.data(), block.Td = Td.data(), block.Tw = Tw.data();
    block.d_try = d_try.data(), block.w_try = w_try.data(), block.d_acc = d_acc.data(), block.w_acc = w_acc.data();
    block.norm = norm.data(), block.accepted_x = ax.data(), block.accepted_y = ay.data();
    block.dir_d = dir_d.data(), block.dir_w = dir_w.data(), block.lambda = lambda.data();
    block.wob = wob.data(), block.tob = tob.data(), block.phase = phase.data(), block.scratch = scratch.data();
    for (int pass = 0; pass < 2; ++pass) {
      const kernels::NewtonPass result = kernels::newton_pass(level, block);
      CHECK(result.failed == expected_failed[pass]);
      for (std::size_t s = 0; s < n; ++s) ties += scratch[6 * n + s] != 0.0 ? 1 : 0;  // decided by std::hypot
    }
    for (std::size_t s = 0; s < n; ++s) {
      CAPTURE(s);
      const ScalarNewton& x = expected[s];
      const double got[] = {d_try[s], w_try[s], d_acc[s], w_acc[s], dir_d[s], dir_w[s], lambda[s], wob[s], tob[s]};
      const double want[] = {x.d_try, x.w_try, x.d_acc, x.w_acc, x.dir_d, x.dir_w, x.lambda, x.wob, x.tob};
      CHECK(std::memcmp(got, want, sizeof got) == 0);
      CHECK(phase[s] == static_cast<double>(x.state));
      // The stored norm is the lanes' sqrt(x^2 + y^2), within a few ulp of hypot's.
      if (std::isfinite(x.norm) && x.norm > 1e-140) CHECK(std::abs(norm[s] - x.norm) <= 1e-15 * x.norm);
    }
  }
  CHECK(ties > 0);                  // the near ties reached the std::hypot path
  CHECK(expected_failed[0] == 32);  // and the failure was seen
}
