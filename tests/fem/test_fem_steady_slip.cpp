// [fem] The torsional FEM solver in steady sliding, against the twist written here from the friction law's formula:
// without the cutting harmonic, started in steady slip, the bit keeps turning with the top and the string carries
// the constant torque T = a + W r_b mu(Omega) (eqs 3.6-3.8), so the bit's angle relative to the top is the static
// twist T sum L / (G J) (eq 3.1) of the two sections. A slow decay gamma_b makes mu(Omega) depend on it
// (e^(-gamma Omega) = 0.17 at 35 rad/s), so the law's velocity weakening, not only its two levels, is seen through
// the solver.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::test::make_plugin;

}  // namespace

TEST_CASE(
    "steady sliding at 35 rad/s: the bit's twist is (a + W r_b "
    "mu(Omega)) sum L / (G J) (eqs 3.1, 3.8)",
    "[fem]") {
  const double omega = 35.0, a = 2.0e4, W = 4.0e5, r_b = 0.22, mu_s = 0.3, mu_c = 0.21, gamma = 0.05;
  const double G = 7.6923e10;
  auto context = seed_context({{"top_speed", omega}}, "central_difference", -1.0, false);
  context->single["bit_rock"] = seed_bit_law({{"harmonic_amplitude", 0.0}});
  context->single["friction"] = make_plugin<drillsim::FrictionLaw>(
      "exponential",
      {{"static_coefficient", mu_s}, {"coulomb_coefficient", mu_c}, {"decay", gamma}, {"stick_tolerance", 0.01}});
  // Started in steady slip (the static twist under the slip torque, turning rigidly); it must stay there, with no
  // stick, for 30 s of the solver's own dynamics.
  run_solver(*context, {{"samples", std::int64_t{1}},
                        {"dt", 2e-4},
                        {"duration", 30.0},
                        {"output_interval", 0.05},
                        {"initial_state", std::string("steady_slip")},
                        {"analysis_start", 10.0},
                        {"leave_reference_time", 20.0},
                        {"density_start", 20.0},
                        {"density_end", 30.0}});
  const Sink& s = context->sink;
  CHECK(s.at("stick_fraction") == 0.0);
  const auto& time = s.column("deterministic_response", "time");
  const auto& angle = s.column("deterministic_response", "bit_angle");
  const auto& speed = s.column("deterministic_response", "relative_speed");
  double angle_sum = 0.0, speed_sum = 0.0, count = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k)
    if (time[k] >= 20.0) {
      angle_sum += angle[k];
      speed_sum += speed[k];
      count += 1.0;
    }
  REQUIRE(count > 100.0);
  const double mu = mu_c + (mu_s - mu_c) * std::exp(-gamma * omega);
  const double torque = a + W * r_b * mu;
  const double twist =
      torque * (1000.0 / (G * polar_moment(0.127, 0.095)) + 200.0 / (G * polar_moment(0.2286, 0.0762)));
  CAPTURE(mu, torque, twist, angle_sum / count, speed_sum / count);
  // The string keeps a small oscillation about the steady state (3e-4 of the twist: the start turns the string
  // rigidly, but the damping's drag differs along it): 1e-3 holds it, and a 1 % error in mu(Omega) moves the twist
  // by 0.5 %; halving gamma_b moves it by 4.8 %.
  CHECK(angle_sum / count == Approx(twist).epsilon(1e-3));
  CHECK(speed_sum / count == Approx(omega).epsilon(1e-3));
}
