// [pi] The drift-aware reflected transition (engines/path_integration/reflected_kernel, docs/path-integration.md
// 6.4) on its own, in 1-D: against the closed form of the reflected Brownian motion with drift (kappa = 0) and
// against the numbers of tests/pi/reflection_drift_reference.py (its closed forms, which that script checks
// against 2,000,000 draws of the Monte Carlo's reflection with the pause).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "engines/path_integration/reflected_kernel.hpp"
#include "pi/pi_test_support.hpp"

namespace {

using namespace drillsim::test::pi;

double reflected_log_free(const engine::ReflectedStep& r, double y) {
  const double d = y - r.start - r.drift;
  return -std::log(r.sigma * std::sqrt(2.0 * std::numbers::pi)) - 0.5 * d * d / (r.sigma * r.sigma);
}

/// The reflected end density free(y) (1 + D(y)) at y > 0.
double reflected_density(const engine::ReflectedStep& r, double y) {
  return std::exp(reflected_log_free(r, y)) + engine::reflected_correction(r, y, reflected_log_free(r, y));
}

struct ReflectedMoments {
  double mass = 0.0, mean = 0.0;
};

/// Midpoint rule over y in (0, s0 + m + 12 sigma).
ReflectedMoments integrate_reflected(const engine::ReflectedStep& r) {
  const int n = 40000;
  const double high = std::max(r.start + r.drift, 0.0) + 12.0 * r.sigma, dy = high / n;
  ReflectedMoments m;
  for (int i = 0; i < n; ++i) {
    const double y = (i + 0.5) * dy, p = reflected_density(r, y);
    m.mass += p * dy;
    m.mean += y * p * dy;
  }
  return m;
}

}  // namespace

TEST_CASE("reflected kernel: the closed form of the reflected Brownian motion with drift (kappa = 0)", "[pi]") {
  // phi(y - s0 - m) + e^{-2 m s0 / s^2} phi(y + s0 - m) - (2 m / s^2) e^{2 m y / s^2} Phi(-(y + s0 + m) / s).
  for (const double m : {0.03, -0.02, 0.0}) {
    const engine::ReflectedStep r{0.01, m, 0.02, 0.0};
    const double s2 = r.sigma * r.sigma;
    for (const double y : {0.0, 0.005, 0.02, 0.05}) {
      auto phi = [&](double z) { return std::exp(-0.5 * z * z / s2) / std::sqrt(2.0 * std::numbers::pi * s2); };
      const double exact = phi(y - r.start - m) + std::exp(-2.0 * m * r.start / s2) * phi(y + r.start - m) -
                           2.0 * m / s2 * std::exp(2.0 * m * y / s2) * normal_cdf(-(y + r.start + m) / r.sigma);
      INFO("m = " << m << ", y = " << y);
      CHECK(reflected_density(r, y) == Approx(exact).epsilon(1e-12).margin(1e-300));
    }
    CHECK(engine::reflected_clipped_share(r) == Approx(0.0).margin(1e-15));  // no pause: nothing clipped
  }
}

TEST_CASE("reflected kernel: the pause's clipped share and mean end (reflection_drift_reference.py)", "[pi]") {
  struct Case {
    double s0, m, s, kappa, mean, clipped;
  };
  // The script's four cases: its closed-form mean end (quadrature) and clipped share.
  for (const Case c : {Case{0.0, 0.19, 0.02, 0.21, 0.19083157894737057, 0.0},
                       Case{0.0, 0.0117, 0.005, 0.21, 0.01254104820265686, 0.0010523392695348521},
                       Case{0.01, 0.01, 0.005, 0.04, 0.020000197633919345, 1.3866652339882598e-06},
                       Case{0.003, -0.002, 0.005, 0.3, 0.0030300884066120914, 0.22168065777340445}}) {
    const engine::ReflectedStep r{c.s0, c.m, c.s, c.kappa};
    INFO("s0 = " << c.s0 << ", m = " << c.m << ", kappa = " << c.kappa);
    REQUIRE(engine::reflected_step_valid(r));
    const double clipped = engine::reflected_clipped_share(r);
    CHECK(clipped == Approx(c.clipped).epsilon(1e-9).margin(1e-15));
    const ReflectedMoments m = integrate_reflected(r);
    CHECK(m.mass + clipped == Approx(1.0).epsilon(1e-8));  // conserved
    CHECK(m.mean == Approx(c.mean).epsilon(1e-7));
    // From the line the mirror image (the drift term dropped) misses the mean (by about sigma^2 / (2 m) for a
    // strong drift); 4 sigma below it (the third case) the two agree to 1e-5.
    if (c.s0 == 0.0) {
      const double kept = (1.0 - c.kappa) / (1.0 + c.kappa), M = c.s0 + c.m;
      double image_mean = 0.0;
      const int n = 40000;
      const double dy = (M + 12.0 * c.s) / n;
      for (int i = 0; i < n; ++i) {
        const double y = (i + 0.5) * dy;
        image_mean += y * dy *
                      (std::exp(-0.5 * (y - M) * (y - M) / (c.s * c.s)) +
                       kept * std::exp(-0.5 * (y + M) * (y + M) / (c.s * c.s))) /
                      (c.s * std::sqrt(2.0 * std::numbers::pi));
      }
      CHECK(std::abs(image_mean - c.mean) > 1e-4 * c.mean);
    }
  }
}

TEST_CASE("reflected kernel: no overflow far from the line or with a strong drift", "[pi]") {
  // e^{2 m y / s^2} and e^{-2 m s0 / s^2} alone would overflow (exponents of 5000 and more).
  for (const engine::ReflectedStep r :
       {engine::ReflectedStep{0.0, 50.0, 1.0, 0.2}, engine::ReflectedStep{0.0, -50.0, 1.0, 0.2},
        engine::ReflectedStep{40.0, -60.0, 1.0, 0.3}, engine::ReflectedStep{80.0, 1.0, 1.0, 0.0}}) {
    INFO("s0 = " << r.start << ", m = " << r.drift);
    const ReflectedMoments m = integrate_reflected(r);
    const double clipped = engine::reflected_clipped_share(r);
    CHECK(std::isfinite(m.mass));
    CHECK(std::isfinite(clipped));
    CHECK(m.mass + clipped == Approx(1.0).epsilon(1e-6));
  }
  CHECK_FALSE(engine::reflected_step_valid(engine::ReflectedStep{0.0, 0.1, 0.02, 1.0}));    // kappa >= 1
  CHECK_FALSE(engine::reflected_step_valid(engine::ReflectedStep{-1e-3, 0.1, 0.02, 0.1}));  // beyond the line
}
