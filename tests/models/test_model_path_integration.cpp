// [models] Path integration of a one-DOF contract model (engines/model/model_path_integration.hpp): the
// Ornstein-Uhlenbeck rotor (a linear drift, whose short-time Gaussian is exact up to RK4's error) against its
// closed form, and the friction equation against the exact Fokker-Planck values within the O(tau) bias measured
// in docs/benchmarks.md (section 2).
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>

#include "engines/model/model_path_integration.hpp"
#include "engines/model/model_system.hpp"
#include "engines/model/stationary_reference.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;
constexpr double path_pi = 3.141592653589793238462643383279502884;

}  // namespace

TEST_CASE("first-order path integration: Ornstein-Uhlenbeck and the friction equation", "[models]") {
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  auto free_rotor = make_plugin<drillsim::ElementModel>(
      "rigid_rotor", {{"inertia", 2.0}, {"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 0.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*free_rotor, friction.get(), system));
  drillsim::path_integration::ScalarGridSpec grid;
  grid.low = -0.5, grid.high = 1.5, grid.cells = 200, grid.break_point = 0.0;  // mean 0.5, sd 0.177
  mc::FirstOrderRun run;
  REQUIRE(mc::path_integrate_first_order(system, 0.01, 0.0, grid, 0.01, run));
  const double variance = path_pi * 0.01 / (2.0 * 0.5);
  CHECK(run.result.mean == Approx(0.5).epsilon(1e-9));
  // Truncating each kernel at 6 sd and renormalising shrinks its variance by ~1e-7 relative (the 2-D engine's
  // moment matching corrects the same effect); measured: var -6.5e-7, P(w < 0) -4.2e-6 (a tail at 2.8 sd).
  CHECK(run.result.second_moment - 0.25 == Approx(variance).epsilon(2e-6));
  CHECK(run.result.below_break == Approx(0.5 * std::erfc(0.5 / std::sqrt(2.0 * variance))).epsilon(1.5e-5));
  CHECK(run.result.residual < 1e-12);

  auto rotor = make_plugin<drillsim::ElementModel>("rigid_rotor",
                                                   {{"damping", 0.5}, {"applied_torque", 0.25}, {"normal_force", 1.0}});
  REQUIRE(mc::make_system(*rotor, friction.get(), system));
  mc::StationaryReference exact;
  REQUIRE(mc::fokker_planck_reference(system, 0.01, 0.0, exact));
  grid.low = -1.6, grid.high = 2.4, grid.cells = 1600;
  REQUIRE(mc::path_integrate_first_order(system, 0.01, 0.0, grid, 1e-3, run));
  // docs/benchmarks.md: on grids fine enough that the error is tau's alone, it halves with tau:
  // E[w] -8.1e-4, P(w < 0) +4.0e-3 at tau = 1e-3.
  CHECK(std::abs(run.result.mean / exact.rate.mean - 1.0) < 1.5e-3);
  CHECK(std::abs(run.result.below_break / exact.rate.negative_probability - 1.0) < 6e-3);
  CHECK(std::abs(run.result.second_moment / exact.rate.second_moment - 1.0) < 5e-4);
  CHECK(run.result.edge_density < 1e-12);

  // The jump off a cell boundary is refused.
  grid.cells = 1599;
  CHECK_FALSE(mc::path_integrate_first_order(system, 0.01, 0.0, grid, 1e-3, run));
}

TEST_CASE("long: second-order path integration: the linear oscillator's exact variance", "[models][long]") {
  auto oscillator = make_plugin<drillsim::ElementModel>("nonlinear_oscillator", {{"stiffness", 1.0}, {"damping", 0.5}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*oscillator, nullptr, system));
  drillsim::path_integration::GridSpec grid;
  grid.x_min = -4.0, grid.x_max = 4.0, grid.x_cells = 40;
  grid.v_min = -4.0, grid.v_max = 4.0, grid.v_cells = 40;
  const double a = path_pi * 0.08 / 0.5;                                  // var(x) = var(v) = pi S0 / (c k)
  const double mean[2] = {0.0, 0.0}, start[3] = {0.5 * a, 0.0, 0.5 * a};  // off the stationary state
  mc::SecondOrderRun run;
  REQUIRE(mc::path_integrate_second_order(system, 0.08, 0.0, grid, 0.2, 150, mean, start, run));
  CHECK(run.second_moment_x == Approx(a).epsilon(2e-3));
  CHECK(run.second_moment_v == Approx(a).epsilon(2e-3));
  CHECK(run.negative_x == Approx(0.5).epsilon(1e-10));
}
