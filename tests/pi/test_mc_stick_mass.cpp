// [pi] The Monte Carlo solver's stick mass at t13 at the config's step against an independent fine-step reference
// (docs/path-integration.md section 6.1, issue 19): tests/pi/stick_mass_reference.py (event-driven stochastic Heun
// of eqs 4.22, 4.8, 4.21, 4.10 from the leave point, marked interval / 1024, 200,000 paths; the same paths at
// interval / 256 differ by 0.00015, se 0.00015): Coulomb law, deterministic mu1, stick mass 0.52087 (se 0.00112).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "pi/mc_test_support.hpp"

using drillsim::test::make_plugin;

TEST_CASE("MC stick mass at t13 at the config's step agrees with a fine-step reference (Coulomb law)", "[pi][sdof]") {
  const drillsim::test::sdof::Components c = drillsim::test::sdof::base_case();
  drillsim::test::sdof::FakeStudy study;
  drillsim::test::sdof::fill_base_case_study(study, c);
  constexpr std::int64_t samples = 40000;
  auto solver = make_plugin<drillsim::Solver>(
      "stick_slip_monte_carlo",
      {{"samples", samples}, {"duration", 1.4}, {"time_step", 0.006}, {"stick_line_crossings", true}});
  REQUIRE(solver->run(study));
  const double mass = study.sink.at("mc.stick_mass.point_13");
  const double se = std::sqrt(mass * (1.0 - mass) / static_cast<double>(samples));
  constexpr double reference = 0.52087, reference_se = 0.00112;
  const double z = (mass - reference) / std::sqrt(se * se + reference_se * reference_se);
  CAPTURE(mass, se, z);
  // k = 2 standard errors of the difference (the criterion). Measured z = 0.80 (0.52305; 0.5227 before the
  // reflection at u = 0 moved onto the path points). It does not resolve the step error the path-point band test
  // removed (0.5251, z = 1.55 with the old node-value test at this seed): the long order test in test_pi_step_order.cpp
  // does.
  CHECK(std::abs(z) < 2.0);
}
