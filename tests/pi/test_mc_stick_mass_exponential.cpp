// [pi] The exponential-law twin of test_mc_stick_mass.cpp (docs/path-integration.md section 6.1, issue 19): the
// Monte Carlo solver's stick mass at t13 at the config's step against the independent fine-step reference
// tests/pi/stick_mass_reference.py (event-driven stochastic Heun of eqs 4.22, 4.8, 4.21, 4.10, marked interval /
// 1024, 200,000 paths): exponential law (friction.decay = 0.3 s/rad, as tests/pi/crossing_convergence.sh sets it),
// deterministic mu1, stick mass 0.54536 (se 0.00111).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "pi/mc_test_support.hpp"

using drillsim::test::make_plugin;

TEST_CASE("MC stick mass at t13 at the config's step agrees with a fine-step reference (exponential law)",
          "[pi][sdof]") {
  drillsim::test::sdof::Components c = drillsim::test::sdof::base_case();
  c.friction = make_plugin<drillsim::FrictionLaw>(
      "exponential",
      {{"static_coefficient", 0.3},
       {"coulomb_coefficient", 0.21},
       {"decay", 0.3},
       {"stick_tolerance", drillsim::test::sdof::tolerance_rad_s(0.003, drillsim::test::sdof::text_omega_n())}});
  drillsim::test::sdof::FakeStudy study;
  drillsim::test::sdof::fill_base_case_study(study, c);
  constexpr std::int64_t samples = 40000;
  auto solver = make_plugin<drillsim::Solver>(
      "stick_slip_monte_carlo",
      {{"samples", samples}, {"duration", 1.4}, {"time_step", 0.006}, {"stick_line_crossings", true}});
  REQUIRE(solver->run(study));
  const double mass = study.sink.at("mc.stick_mass.point_13");
  const double se = std::sqrt(mass * (1.0 - mass) / static_cast<double>(samples));
  constexpr double reference = 0.54536, reference_se = 0.00111;
  const double z = (mass - reference) / std::sqrt(se * se + reference_se * reference_se);
  CAPTURE(mass, se, z);
  // k = 2 standard errors of the difference (the criterion). Measured z = -0.38 (0.5443). With the
  // reflection at u = 0 tested on the node values (block_simulation reflect_at_zero before the path points) the
  // CLI gave 0.5307 at 0.006 s, z about -4.8 (docs/path-integration.md section 6.1).
  CHECK(std::abs(z) < 2.0);
}
