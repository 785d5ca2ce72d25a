// [models] monte_carlo's reflection at u = 0 where the contact cannot hold (engines/model/contact_events.cpp,
// reflect_at_zero; docs/path-integration.md section 2.2, eqs 4.8, 4.21), on one Euler-Maruyama step of the rigid
// rotor J w' = T0 - F_N r mu_k sgn w + xi whose contact cannot hold (T0 > F_N r mu_s). In slip forwards the speed is
// a Brownian motion with the constant drift mu = (T0 - F_N r mu_k) / J and diffusion G (Euler-Maruyama's step end is
// exactly that), and below u = 0 the reversed friction pushes it back with b = (T0 + F_N r mu_k) / J. The scheme's
// end is max(0, s1 + L (1 - mu / b)), L = max(0, -min): its mean is a quadrature of the joint law of the end and the
// minimum of a drifted Brownian motion (the reflection principle), checked itself at mu / b = 0 against the closed form
// of the reflected Brownian motion with drift, P(R_h <= y) = Phi((y - s0 - mu h) / s) - e^{2 mu y / G}
// Phi((-y - s0 - mu h) / s), s = sqrt(G h).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "models/rigid_rotor_step.hpp"

namespace {

namespace mc = drillsim::model_mc;
constexpr double reflection_pi = 3.141592653589793238462643383279502884;

// J = 2 kg m^2, T0 = 0.8 N m, F_N r = 1 N m, mu_s = 0.6 (capacity 0.6 N m < T0: cannot hold), mu_k = 0.5:
// mu = 0.15 rad/s^2, b = 0.65 rad/s^2; G = 0.25 rad^2/s^3, dt = 0.01 s: sqrt(G dt) = 0.05 rad/s, e = 0.01 rad/s.
constexpr double reflection_inertia = 2.0, reflection_torque = 0.8, reflection_tolerance = 0.01, reflection_G = 0.25;
constexpr double reflection_dt = 0.01, reflection_mu = 0.15, reflection_b = 0.65;

double reflection_phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// Simpson's rule of f over [a, b] with n (even) intervals.
template <class F>
double reflection_simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int j = 1; j < n; ++j) sum += (j % 2 == 1 ? 4.0 : 2.0) * f(a + j * h);
  return sum * h / 3.0;
}

/// E[max(0, s1 + c L)] for the Brownian motion with drift mu and diffusion G from s0 over h: s1 ~ N(s0 + mu h, G h)
/// and, given s1, P(L > l) = exp(-2 (s0 + l)(s1 + l) / (G h)) for l >= max(0, -s1); so E[. | s1] = max(0, s1) +
/// c int_{l0}^inf P(L > l) dl, l0 = max(0, -s1 / c), a Gaussian integral in l.
double reflection_scheme_mean(double s0, double c) {
  const double h = reflection_dt, variance = reflection_G * h, s = std::sqrt(variance), mean = s0 + reflection_mu * h;
  const double k = 2.0 / variance;
  const auto given_end = [&](double s1) {
    const double l0 = std::max(0.0, -s1 / c), a = 0.5 * (s0 + s1);
    const double tail = 0.5 * std::sqrt(reflection_pi / k) * std::exp(k * (s1 - s0) * (s1 - s0) / 4.0) *
                        std::erfc(std::sqrt(k) * (l0 + a));
    const double density = std::exp(-0.5 * (s1 - mean) * (s1 - mean) / variance) / (s * std::sqrt(2.0 * reflection_pi));
    return density * (std::max(0.0, s1) + c * tail);
  };
  return reflection_simpson(given_end, mean - 10.0 * s, mean + 10.0 * s, 4000);
}

/// E[R_h] of the reflected Brownian motion with drift from s0, from its distribution function.
double reflected_mean_closed_form(double s0) {
  const double h = reflection_dt, s = std::sqrt(reflection_G * h), m = s0 + reflection_mu * h;
  const auto above = [&](double y) {
    return 1.0 - (reflection_phi((y - m) / s) -
                  std::exp(2.0 * reflection_mu * y / reflection_G) * reflection_phi((-y - m) / s));
  };
  return reflection_simpson(above, 0.0, m + 12.0 * s, 4000);
}

/// The end speeds of one step of `samples` samples from w0 (0: stuck, leaves in the step), in blocks of `block`.
std::vector<double> reflection_one_step(double w0, std::size_t samples, std::size_t block, bool crossings,
                                        mc::Scheme scheme) {
  // The fields in order: inertia, torque, tolerance, G, dt, start speed, crossings, scheme, seed, streams.
  const drillsim::test::RigidRotorStep step{reflection_inertia,
                                            reflection_torque,
                                            reflection_tolerance,
                                            reflection_G,
                                            reflection_dt,
                                            w0,
                                            crossings,
                                            scheme,
                                            20261225,
                                            5,
                                            6};
  const drillsim::test::RigidRotorRun run = drillsim::test::rigid_rotor_step(step, samples, block);
  std::size_t stuck = 0;
  for (std::uint8_t flag : run.stuck) stuck += flag;
  REQUIRE(stuck == 0);  // the contact cannot hold: every sample slips at the step's end
  return run.speed;
}

struct ReflectionMoments {
  double mean = 0.0, se = 0.0;
};

ReflectionMoments reflection_moments(const std::vector<double>& values) {
  double sum = 0.0, squares = 0.0;
  for (double value : values) sum += value;
  const double n = static_cast<double>(values.size()), mean = sum / n;
  for (double value : values) squares += (value - mean) * (value - mean);
  return {mean, std::sqrt(squares / (n - 1.0) / n)};
}

}  // namespace

// 200,000 samples, k = 4 se. From stuck (s0 = 0, the leave) and from an unarmed slip inside the band (s0 = 0.005
// rad/s): scheme means 0.0332582 and 0.0343712 rad/s, measured z = +0.33 and +0.32; mutations: without the pause (0.23
// E[L] higher) z = +109 and +95, without the reflection (the free end, near 0.0015 and 0.0065) z = -283 and -249.
// Euler-Maruyama: stochastic Heun's predictor sees the reversed friction where it crosses u = 0, which moves this mean
// by +5.9 and +5.2 se (1 %) before its predictor kept the slip direction's friction (the next test).
TEST_CASE("monte_carlo reflection at u = 0: one step's mean end speed against the reflected Brownian motion",
          "[models]") {
  const double c = 1.0 - reflection_mu / reflection_b;
  for (const double s0 : {0.0, 0.005}) {
    const double pure = reflection_scheme_mean(s0, 1.0), closed = reflected_mean_closed_form(s0);
    INFO("s0 = " << s0 << ": E[s1 + L] by quadrature " << pure << ", closed form " << closed);
    CHECK(std::abs(pure - closed) < 1e-9);
    const double expected = reflection_scheme_mean(s0, c);
    const ReflectionMoments with =
        reflection_moments(reflection_one_step(s0, 200000, 200000, true, mc::Scheme::euler_maruyama));
    // The free end (crossings off) is 250 se away: fewer samples see it.
    const ReflectionMoments without =
        reflection_moments(reflection_one_step(s0, 20000, 20000, false, mc::Scheme::euler_maruyama));
    INFO("scheme mean " << expected << " (pure reflection " << pure << "), Monte Carlo " << with.mean << " +- "
                        << with.se << " (z = " << (with.mean - expected) / with.se << "); without crossings "
                        << without.mean);
    CHECK(std::abs(with.mean - expected) < 4.0 * with.se);
    CHECK(std::abs(without.mean - expected) > 40.0 * with.se);
  }
}

TEST_CASE("monte_carlo reflection at u = 0: the draws do not depend on the block split", "[models]") {
  const std::vector<double> whole = reflection_one_step(0.0, 2000, 2000, true, mc::Scheme::heun),
                            sevens = reflection_one_step(0.0, 2000, 7, true, mc::Scheme::heun);
  CHECK(whole == sevens);
  const std::vector<double> free_end = reflection_one_step(0.0, 2000, 2000, false, mc::Scheme::heun);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < whole.size(); ++i) changed += whole[i] != free_end[i] ? 1 : 0;
  CHECK(changed > 1000);  // most paths from the line reach it again: the test sees the reflection
}

// Stochastic Heun's predictor keeps the friction of the slip direction where it crosses u = 0 (contact_events.cpp,
// unreverse_predictor): the path is reflected there, so it never sees the reversed friction inside the step. With the
// rotor's constant drift the corrector's mean rate is then the predictor's, and Heun's step ends are Euler-Maruyama's
// (whose mean the test above checks against the quadrature) to rounding. Before, the predictor saw the reversed
// friction and the mean end speed was +5.9 and +5.2 se (200,000 samples; 1 %) above the scheme's.
TEST_CASE("monte_carlo reflection at u = 0: Heun's predictor keeps the slip direction's friction", "[models]") {
  for (const double s0 : {0.0, 0.005}) {
    const std::vector<double> heun = reflection_one_step(s0, 20000, 20000, true, mc::Scheme::heun),
                              euler = reflection_one_step(s0, 20000, 20000, true, mc::Scheme::euler_maruyama);
    double largest = 0.0;
    for (std::size_t i = 0; i < heun.size(); ++i) largest = std::max(largest, std::abs(heun[i] - euler[i]));
    INFO("s0 = " << s0 << ": largest |Heun - Euler-Maruyama| end speed " << largest << " rad/s");
    CHECK(largest < 1e-12);
  }
}
