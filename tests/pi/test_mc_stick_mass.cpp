// [pi] The Monte Carlo solver's stick mass at t13 at the config's step against an independent fine-step reference
// (docs/path-integration.md section 6.1, issue 19): tests/pi/stick_mass_reference.py (event-driven stochastic Heun
// of eqs 4.22, 4.8, 4.21, 4.10 from the leave point, marked interval / 1024, 200,000 paths; the same paths at
// interval / 256 differ by 0.00015, se 0.00015), deterministic mu1: Coulomb law, stick mass 0.52087 (se 0.00112);
// exponential law (friction.decay = 0.3 s/rad, as tests/pi/crossing_convergence.sh sets it), 0.54536 (se 0.00111).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "pi/mc_test_support.hpp"

using drillsim::test::make_plugin;
namespace sdof = drillsim::test::sdof;

namespace {

struct Agreement {
  double mass, se, z;
};

/// The base case's Monte Carlo at 0.006 s with friction law `c.friction`, 40,000 samples: its t13 stick mass, se
/// and z against `reference` (se `reference_se`), with both standard errors.
Agreement stick_mass_z(const sdof::Components& c, double reference, double reference_se) {
  sdof::FakeStudy study;
  sdof::fill_base_case_study(study, c);
  constexpr std::int64_t samples = 40000;
  auto solver = make_plugin<drillsim::Solver>(
      "stick_slip_monte_carlo",
      {{"samples", samples}, {"duration", 1.4}, {"time_step", 0.006}, {"stick_line_crossings", true}});
  REQUIRE(solver->run(study));
  const double mass = study.sink.at("mc.stick_mass.point_13");
  const double se = std::sqrt(mass * (1.0 - mass) / static_cast<double>(samples));
  return {mass, se, (mass - reference) / std::sqrt(se * se + reference_se * reference_se)};
}

}  // namespace

TEST_CASE("MC stick mass at t13 at the config's step agrees with a fine-step reference (Coulomb law)", "[pi][sdof]") {
  const Agreement a = stick_mass_z(sdof::base_case(), 0.52087, 0.00112);
  CAPTURE(a.mass, a.se, a.z);
  // k = 2 standard errors of the difference (the criterion). Measured z = 0.80 (0.52305; 0.5227 before the
  // reflection at u = 0 moved onto the path points). It does not resolve the step error the path-point band test
  // removed (0.5251, z = 1.55 with the old node-value test at this seed): the long order test in
  // test_pi_step_order.cpp does.
  CHECK(std::abs(a.z) < 2.0);
}

TEST_CASE("MC stick mass at t13 at the config's step agrees with a fine-step reference (exponential law)",
          "[pi][sdof]") {
  sdof::Components c = sdof::base_case();
  c.friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3},
                      {"coulomb_coefficient", 0.21},
                      {"decay", 0.3},
                      {"stick_tolerance", sdof::tolerance_rad_s(0.003, sdof::text_omega_n())}});
  const Agreement a = stick_mass_z(c, 0.54536, 0.00111);
  CAPTURE(a.mass, a.se, a.z);
  // k = 2 standard errors of the difference. Measured z = -0.38 (0.5443). With the reflection at u = 0 tested
  // between node values (block_simulation reflect_at_zero before the path points) the CLI gave 0.5307 at 0.006 s
  // (z about -4.8, docs/path-integration.md section 6.1); mutation mc_reflect_path_point: z = -2.86.
  CHECK(std::abs(a.z) < 2.0);
}
