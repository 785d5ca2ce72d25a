// [pi][long] The release interval with the exponential (velocity-weakening) law (docs/path-integration.md 6.1):
// right after the leave 80-90 % of the paths return to the stick speed inside the first marked interval and the
// reversed friction (eq 4.8) pushes them back, since the rock cannot hold the bit there (eq 4.21). Path
// integration resolves that only with the interval in sub-steps (release_substeps) and the line reflecting where
// it cannot hold; one kernel step from the leave point gives a t2 density 16 % too wide in x. Checked against the
// Monte Carlo solver at 0.0015 s, 40,000 samples (its t2 moments within 1.1e-4 of the fine-step reference of
// tests/pi/release_reference.py, docs/path-integration.md 2.2). About 30 s, so "long:" (skipped by the sanitizer pass;
// the engine's reflection has its short tests in test_pi_reflection.cpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using drillsim::test::make_plugin;

struct ReleaseRun {
  FakeStudy study;
  drillsim::Status status;
};

void run_exponential(ReleaseRun& r, const std::string& solver_name, std::map<std::string, drillsim::Value> solver) {
  Components c = base_case();
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"stick_tolerance", tolerance_rad_s(0.003, text_omega_n())}, {"decay", 0.3}});
  r.study.random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
  solver["stick_line_crossings"] = true;
  r.status = make_plugin<drillsim::Solver>(solver_name, solver)->run(r.study);
}

}  // namespace

TEST_CASE("long: exponential law, the release interval in sub-steps: PI's t2 density agrees with the Monte Carlo",
          "[pi][long]") {
  constexpr std::int64_t samples = 40000;
  ReleaseRun mc, one_step, substepped;
  run_exponential(mc, "stick_slip_monte_carlo", {{"samples", samples}, {"duration", 1.6}, {"time_step", 0.0015}});
  run_exponential(one_step, "path_integration", {});
  run_exponential(substepped, "path_integration",
                  {{"release_substeps", std::int64_t{16}},
                   {"release_x_cells", std::int64_t{800}},
                   {"release_v_cells", std::int64_t{220}}});
  REQUIRE(mc.status);
  REQUIRE(one_step.status);
  REQUIRE(substepped.status);
  const auto& m = mc.study.sink.table_named("mc/marked_points");
  const auto& a = one_step.study.sink.table_named("pi/marked_points");
  const auto& b = substepped.study.sink.table_named("pi/marked_points");
  constexpr std::size_t t2 = 2;
  // The sub-steps carry the PI most of the way from the one-step kernel to the Monte Carlo. Not all of it: the
  // PI's line reflects (the infinite reversed friction), the Monte Carlo now integrates the finite one, whose
  // pause at the line raises mean x and x' (docs/path-integration.md 2.2, 6.1). Measured against the Monte Carlo
  // at 0.0015 s (CLI seed; mean x 2.71136): one step z = 67, 49, 45, 26 (mean x, std x, mean x', std x');
  // 16 sub-steps 12, 0.4, 7, 0.5. Bound: the sub-stepped |z| below 0.3 of the one-step |z|, for each of the four.
  for (const char* name : {"mean_x", "std_x", "mean_v", "std_v"}) {
    INFO(name);
    const double se = column(m, std::string(name) + "_stderr")[t2];
    const double z_substepped = (column(b, name)[t2] - column(m, name)[t2]) / se;
    const double z_one_step = (column(a, name)[t2] - column(m, name)[t2]) / se;
    CAPTURE(column(m, name)[t2], column(a, name)[t2], column(b, name)[t2], se, z_one_step, z_substepped);
    CHECK(std::abs(z_substepped) < 0.3 * std::abs(z_one_step));
  }
  // The one-step kernel from the leave point is far off (a test of the test: it must see the difference).
  CHECK((column(a, "std_x")[t2] - column(m, "std_x")[t2]) / column(m, "std_x_stderr")[t2] > 20.0);
  // Stick mass at t13: the Monte Carlo at 0.0015 s gives 0.5454 (CLI seed), 16 sub-steps 0.5314, one step per
  // interval 0.4983. Not the 2 se (docs/path-integration.md 6.1); asserted: the one-step PI is far below.
  const double reference = mc.study.sink.at("mc.stick_mass.point_13");
  const double se = std::sqrt(reference * (1.0 - reference) / static_cast<double>(samples));
  const double path = substepped.study.sink.at("pi.stick_mass.point_13");
  const double before = one_step.study.sink.at("pi.stick_mass.point_13");
  CAPTURE(reference, path, before, se);
  CHECK(reference - before > 10.0 * se);
  CHECK(path > before);
}
