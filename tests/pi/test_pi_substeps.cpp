// [pi] Path integration keeps its probability or says so (issue 13 item 7), and its sub-steps converge: on a grid
// that resolves the shortest sub-step, substeps 1, 2 and 4 give the same density moments at t2 and t3; on the
// seed's grid, sub-steps too short for the node spacing fail the run (exit 3) instead of losing the probability
// with exit 0; probability leaving through a grid bound fails the run naming that bound.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

struct SubstepRun {
  FakeStudy study;
  drillsim::Status status;
};

/// path_integration on the base case with white noise S0 = 2e-4; `decay` > 0: the exponential law.
void run_substeps(SubstepRun& r, std::map<std::string, drillsim::Value> solver, double decay = 0.0) {
  Components c = base_case();
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = c.friction;
  if (decay > 0.0)
    r.study.single["friction"] = make_plugin<drillsim::FrictionLaw>(
        "exponential", {{"stick_tolerance", tolerance_rad_s(0.003, text_omega_n())}, {"decay", decay}});
  r.study.random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
  r.status = make_plugin<drillsim::Solver>("path_integration", solver)->run(r.study);
}

/// The first two marked intervals (t1 -> t3) on a grid around them: x nodes at most 5.4e-4 apart against
/// sigma_x = 4.5e-4 of a quarter interval, v nodes at most 4e-3 apart against sigma_v|x = 5e-3. The density
/// leaves this grid after t3 (through v_min), so the outflow limit is lifted and only t2, t3 are compared.
/// With the mirror image at the unheld line (reflection_drift = false): the drift-aware reflection freezes the
/// drift over a step and places a reflected path at its free x, so its sub-steps converge (towards the fine
/// reference, docs/path-integration.md 6.4: t2 mean x 2.693343 at one step, 2.693205 at 16) instead of agreeing
/// with the one exact step this test checks the quadrature against.
std::map<std::string, drillsim::Value> window(std::int64_t substeps) {
  return {{"x_min", 2.55},        {"x_max", 2.8},       {"x_cells", std::int64_t{160}},
          {"v_min", -0.2},        {"v_max", 0.45},      {"v_cells", std::int64_t{55}},
          {"substeps", substeps}, {"max_outside", 1.0}, {"reflection_drift", false}};
}

}  // namespace

TEST_CASE("long: path_integration: substeps 1, 2, 4 agree on a grid that resolves the shortest sub-step",
          "[pi][long]") {
  for (const double decay : {0.0, 0.3}) {
    INFO("friction decay " << decay << " s/rad (0: Coulomb)");
    SubstepRun one, two, four;
    run_substeps(one, window(1), decay);
    run_substeps(two, window(2), decay);
    run_substeps(four, window(4), decay);
    REQUIRE(one.status);
    REQUIRE(two.status);
    REQUIRE(four.status);
    const auto& a = one.study.sink.table_named("pi/marked_points");
    for (const SubstepRun* other : {&two, &four}) {
      const auto& b = other->study.sink.table_named("pi/marked_points");
      // The exponential law keeps the speed up longer: its density leaves this grid between t2 and t3.
      for (std::size_t k = 2; k <= (decay > 0.0 ? 2u : 3u); ++k) {
        INFO("point " << k);
        REQUIRE(column(b, "outside")[k] < 1e-9);  // everything still on this grid
        // Coulomb: the kernel is exact for any step, so only the quadrature differs (measured <= 2e-6 in the
        // means, 1.5e-3 relative in the stds); the bounds are 3-10 x that, and the seed grid's failure (0.6 of the
        // probability lost at substeps = 4) would exceed them by orders of magnitude.
        // Exponential: the means agree (measured 1.2e-4 in x, 3.7e-4 in x' at t2 between 1 and 4 sub-steps), the
        // stds do not converge (-1.1 % at 2, -5.3 % at 4 sub-steps): probability that returns to the stick line
        // near the leave point (negative damping of the velocity-weakening law) is re-released from the line
        // at omega~ after every sub-step, which docs/path-integration.md section 7 describes. Only the means
        // are asserted for it.
        const bool coulomb = decay == 0.0;
        CHECK(column(b, "mean_x")[k] == Approx(column(a, "mean_x")[k]).margin(coulomb ? 2e-5 : 5e-4));
        CHECK(column(b, "mean_v")[k] == Approx(column(a, "mean_v")[k]).margin(coulomb ? 2e-5 : 1e-3));
        if (coulomb) {
          CHECK(column(b, "std_x")[k] == Approx(column(a, "std_x")[k]).epsilon(5e-3));
          CHECK(column(b, "std_v")[k] == Approx(column(a, "std_v")[k]).epsilon(5e-3));
        }
      }
    }
  }
}

TEST_CASE("path_integration fails (diverged) when probability is lost, naming what to change", "[pi]") {
  SECTION("the seed's grid with 4 sub-steps: kernels narrower than the x node spacing") {
    // Refused before the first step since the kernel-resolution rule (docs/path-integration.md 8.1: the x-kernel
    // is 0.10 of the node gap); it used to run until the lost probability exceeded max_outside.
    SubstepRun r;
    run_substeps(r, {{"substeps", std::int64_t{4}}});
    REQUIRE_FALSE(r.status);
    CHECK(r.status.code() == drillsim::StatusCode::invalid_parameter);
    CHECK(r.status.key() == "substeps");
    CHECK_THAT(r.status.message(), Contains("x_cells of at least"));
  }
  SECTION("a grid that cuts off the slip stage: the bound is named") {
    SubstepRun r;
    run_substeps(r, {{"v_min", -0.3}});  // the mean speed reaches -0.53 at t7
    REQUIRE_FALSE(r.status);
    CHECK(r.status.code() == drillsim::StatusCode::diverged);
    CHECK_THAT(r.status.message(), Contains("through 'v_min' = -0.3: widen 'v_min'"));
  }
  SECTION("the base case keeps its probability and reports the outflow") {
    SubstepRun r;
    run_substeps(r, {});
    REQUIRE(r.status);
    CHECK(r.study.sink.at("pi.outside_total") < 1e-12);
    CHECK(r.study.sink.at("pi.unresolved") == 0.0);
    const auto& balance = r.study.sink.table_named("pi/balance");
    CHECK(column(balance, "step_outflow").size() == 13);
  }
}

TEST_CASE("stick_slip_monte_carlo: a transition log cut by max_recorded_cycles stops the run, naming it", "[pi]") {
  // 20 deterministic cycles are simulated, 1 leave/entry pair kept: before, R and the stick time were computed
  // from the first 4 transitions with exit 0 (mc.log_overflow_samples only counted the cut samples).
  SubstepRun r;
  Components c = base_case();
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = c.friction;
  r.study.random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
  r.status = make_plugin<drillsim::Solver>("stick_slip_monte_carlo",
                                           {{"samples", std::int64_t{8}}, {"max_recorded_cycles", std::int64_t{1}}})
                 ->run(r.study);
  REQUIRE_FALSE(r.status);
  CHECK_THAT(r.status.message(),
             Contains("8 samples had more than 4 stick/slip transitions") && Contains("raise 'max_recorded_cycles'"));
}
