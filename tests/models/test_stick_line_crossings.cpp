// [models] monte_carlo's stick-line crossings inside a step (engines/model/contact_events.hpp,
// mc::set_stick_line_crossings; docs/path-integration.md section 2.1), on one step of the rigid rotor
// J w' = T0 - F_N r mu_k sgn w + xi (c = 0: a constant drift in slip, so stochastic Heun's step is the exact
// transition of a Brownian motion with drift and the closed form below is exact for the continuous path):
//   (a) the probability of entering stick in one step against the first passage of the sliding speed to the band,
//       which the step-end test alone undercounts by about half here;
//   (b) the crossing draws are the same per sample whatever the block split (counter-based streams).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "models/rigid_rotor_step.hpp"

namespace {

namespace mc = drillsim::model_mc;

double crossing_phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// J = 2 kg m^2 (so a G without the 1 / M^2 of eq 4.22's dimensional form is caught), T0 = 0.1 N m, F_N r = 1 N m,
// mu_s = 0.6, mu_k = 0.5: in slip forwards w' = (0.1 - 0.5) / 2 = -0.2 rad/s^2; stuck, the holding torque 0.1 N m is
// within the capacity 0.6 N m. G = 2 pi S0 / J^2 = 0.25 rad^2/s^3, dt = 0.01 s: sqrt(G dt) = 0.05 rad/s.
constexpr double crossing_inertia = 2.0, crossing_drift = -0.2, crossing_tolerance = 0.01, crossing_G = 0.25;
constexpr double crossing_dt = 0.01, crossing_start = crossing_tolerance + 0.05;  // w0: d0 = 0.05 from the band

using CrossingRun = drillsim::test::RigidRotorRun;

/// One step of `samples` samples from w0 = crossing_start, in blocks of `block` samples.
CrossingRun crossing_one_step(std::size_t samples, std::size_t block, bool crossings) {
  const drillsim::test::RigidRotorStep step{.inertia = crossing_inertia,
                                            .tolerance = crossing_tolerance,
                                            .diffusion = crossing_G,
                                            .dt = crossing_dt,
                                            .start_speed = crossing_start,
                                            .crossings = crossings};
  return drillsim::test::rigid_rotor_step(step, samples, block);
}

}  // namespace

// Exact: the distance to the band D = w - e is a Brownian motion with drift a = -0.2 and diffusion G from D0 = 0.05;
// P(min D <= 0 on [0, dt]) = Phi((-D0 - a dt) / s) + e^{-2 a D0 / G} Phi((-D0 + a dt) / s), s = sqrt(G dt):
// 0.16853 + 0.16159 = 0.33012; the step end alone sees P(D(dt) <= 0) = 0.16853. 100,000 samples: se 0.00149, k = 4
// (the step-end answer is 108 se away). Measured: 0.33166 (z = +1.0), step end 0.16940 (z = +0.7).
TEST_CASE("monte_carlo stick-line crossings: one step's stick entry against the first passage of the speed",
          "[models]") {
  const std::size_t samples = 100000;
  const double s = std::sqrt(crossing_G * crossing_dt), d0 = crossing_start - crossing_tolerance;
  const double a = crossing_drift * crossing_dt;
  const double at_end = crossing_phi((-d0 - a) / s);
  const double exact = at_end + std::exp(-2.0 * crossing_drift * d0 / crossing_G) * crossing_phi((-d0 + a) / s);
  const double n = static_cast<double>(samples), se = std::sqrt(exact * (1.0 - exact) / n),
               se_end = std::sqrt(at_end * (1.0 - at_end) / n);
  const auto fraction = [n](const CrossingRun& run) {
    double stuck = 0.0;
    for (std::uint8_t flag : run.stuck) stuck += flag;
    return stuck / n;
  };
  const CrossingRun with = crossing_one_step(samples, samples, true),
                    without = crossing_one_step(samples, samples, false);
  const double p = fraction(with), p_end = fraction(without);
  INFO("exact " << exact << ", with crossings " << p << ", step ends only " << p_end << " (exact " << at_end << "), se "
                << se);
  CHECK(std::abs(p - exact) < 4.0 * se);
  CHECK(std::abs(p_end - at_end) < 4.0 * se_end);
  CHECK(without.bridge_entries == 0);
  // Both runs step the same noise, so the entries beyond the difference are the crossing draws (the rotor holds).
  CHECK(static_cast<double>(with.bridge_entries) == std::round((p - p_end) * n));
}

TEST_CASE("monte_carlo stick-line crossings: the draws do not depend on the block split", "[models]") {
  const CrossingRun whole = crossing_one_step(2000, 2000, true), sevens = crossing_one_step(2000, 7, true);
  CHECK(whole.stuck == sevens.stuck);
  CHECK(whole.bridge_entries == sevens.bridge_entries);
  CHECK(whole.bridge_entries > 100);  // about 0.16 x 2000: the test sees the draws
}
