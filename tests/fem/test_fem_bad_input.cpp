// [fem] Bad input to the torsional FEM solver: each refusal names the key, the rule and the value found.
#include <catch2/catch.hpp>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::Value;
using drillsim::test::make_plugin;

std::map<std::string, Value> valid_run() {
  return {{"samples", std::int64_t{1}},
          {"dt", 2e-4},
          {"duration", 2.0},
          {"output_interval", 0.01},
          {"analysis_start", 1.0},
          {"leave_reference_time", 1.5},
          {"density_start", 1.0},
          {"density_end", 2.0}};
}

/// The message of the solver's constructor or run() for `changes` applied to a valid run.
std::string refusal(const std::map<std::string, Value>& changes, std::unique_ptr<Context> context = nullptr) {
  auto run = valid_run();
  for (const auto& [k, v] : changes) run[k] = v;
  if (!context) context = seed_context({}, "central_difference", -1.0);
  try {
    run_solver(*context, run);
  } catch (const std::exception& error) {
    return error.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("the valid short run (the base of every refusal below) runs and covers [0, duration]", "[fem]") {
  // The control for the refusals: each of them changes one value of this run, which itself must run in full.
  auto context = seed_context({}, "central_difference", -1.0);
  run_solver(*context, valid_run());
  const auto& time = context->sink.column("deterministic_response", "time");
  REQUIRE(time.size() == 201);  // 2 s at output_interval 0.01 s, both ends
  CHECK(time.front() == 0.0);
  CHECK(time.back() == Approx(2.0).margin(1e-9));
}

TEST_CASE("a step above the stability limit is refused with both numbers and the key", "[fem]") {
  const std::string m = refusal({{"dt", 4e-3}, {"output_interval", 0.02}});
  CAPTURE(m);
  CHECK_THAT(m, Catch::Contains("'solver.dt' = 0.004 s is above the stability limit 0.0037"));
  CHECK_THAT(m, Catch::Contains("dt < 2 / omega_max (eq 3.12)"));
  CHECK_THAT(m, Catch::Contains("omega_max = 540"));
  // A coarser mesh raises the limit: the same step is then accepted.
  auto coarse = seed_context({{"sections", std::vector<drillsim::ParameterSet>{section(1000.0, 0.127, 0.095, 5),
                                                                               section(200.0, 0.2286, 0.0762, 2)}}},
                             "central_difference", -1.0);
  CHECK(refusal({{"dt", 4e-3}, {"output_interval", 0.02}}, std::move(coarse)) == "accepted");
}

TEST_CASE("output and reference times outside the run are refused naming the key", "[fem]") {
  CHECK_THAT(refusal({{"output_start", 3.0}}), Catch::Contains("[solver] output_start: 3 s is outside the run [0, 2]"));
  CHECK_THAT(refusal({{"output_end", 2.5}}), Catch::Contains("[solver] output_end: 2.5 s is outside the run"));
  CHECK_THAT(refusal({{"leave_reference_time", 184.2}}),
             Catch::Contains("[solver] leave_reference_time: 184.2 s is outside the run [0, 2]"));
  CHECK_THAT(refusal({{"density_end", 3.0}}),
             Catch::Contains("[solver] density_end: 3 s is outside the stored outputs"));
  CHECK_THAT(refusal({{"analysis_start", 2.0}}),
             Catch::Contains("[solver] analysis_start: 2 s leaves no analysis window"));
  CHECK_THAT(refusal({{"duration", 2.00003}}),
             Catch::Contains("[solver] duration: 'duration' / 'dt' = 10000.15 is not a whole number"));
  CHECK_THAT(refusal({{"output_interval", 0.0101}}),
             Catch::Contains("[solver] output_interval: 'output_interval' / 'dt' = 50.5 is not a whole number"));
}

TEST_CASE("components that do not fit are refused naming the table", "[fem]") {
  auto wrong_unit = seed_context({}, "central_difference", -1.0);
  wrong_unit->random.emplace_back("bit_torque", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 15.0}}));
  CHECK_THAT(refusal({}, std::move(wrong_unit)), Catch::Contains("[random.bit_torque] unit = '1'"));
  auto unknown = seed_context({}, "central_difference", -1.0);
  unknown->random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 15.0}}));
  CHECK_THAT(refusal({}, std::move(unknown)), Catch::Contains("[random.kinetic_friction] is not an input"));
  auto no_friction = seed_context({}, "central_difference", -1.0);
  no_friction->single.erase("friction");
  CHECK_THAT(refusal({}, std::move(no_friction)), Catch::Contains("[bit_rock] needs a [friction] law"));
  auto not_integrator = seed_context({}, "central_difference", -1.0);
  not_integrator->single["integrator"] = make_plugin<drillsim::Solver>("torsional_monte_carlo");
  CHECK_THAT(refusal({}, std::move(not_integrator)),
             Catch::Contains("[integrator] names a solver that is not a time integrator"));
}
