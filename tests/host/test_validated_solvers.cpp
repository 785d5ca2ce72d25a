// `run` runs the solver objects check_plan validated (host/src/study_check.hpp), so what a solver's validate()
// found is not computed again: monte_carlo's leave_stick cycle (plugins/solvers/monte_carlo/leave_stick.hpp) is
// searched once per case, and the results are bit for bit those of a run that searches again. Observable without
// timing: summary.json's leave_stick.run_searches, the searches the run itself made (0: it ran validate()'s plan).
#include <catch2/catch.hpp>
#include <regex>
#include <string>
#include <vector>

#include "host/config_fixture.hpp"
#include "study_check.hpp"
#include "study_runner.hpp"

namespace {

/// The composed ch4 config (two cases, deterministic and Gaussian mu1) at 20 samples over 1.5 s, with `extra`.
drillsim::host::StudyPlan composed_plan(const std::vector<std::string>& extra = {}) {
  std::vector<drillsim::host::Override> overrides;
  for (const char* o : {"solver.samples=20", "solver.duration=1.5", "solver.leave_stick_search_duration=40"})
    overrides.push_back(drillsim::host::parse_override(o));
  for (const auto& o : extra) overrides.push_back(drillsim::host::parse_override(o));
  return drillsim::host::load_study(
      std::string(DRILLSIM_SOURCE_DIR) + "/configs/benchmarks/ch4_sdof_stick_slip_composed.toml",
      drillsim::test::builtin_registry(), overrides, std::nullopt);
}

std::string summary_of(const drillsim::host::StudyPlan& plan, drillsim::host::ValidatedSolvers* validated) {
  drillsim::host::RunOptions options;
  options.threads = 1;
  options.quiet = true;
  options.publish = false;
  options.validated = validated;
  return drillsim::host::run_study(plan, drillsim::test::builtin_registry(), options).summary_json;
}

const std::regex run_searches_key(R"re("run_searches": *([0-9.]+))re");

/// leave_stick.run_searches of every case, in summary order.
std::vector<std::string> run_searches(const std::string& summary) {
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(summary.begin(), summary.end(), run_searches_key); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1].str());
  return out;
}

std::string without_run_searches(const std::string& summary) {
  return std::regex_replace(summary, run_searches_key, "\"run_searches\": #");
}

}  // namespace

TEST_CASE("host: run takes the solver objects check validated, so monte_carlo's leave_stick search runs once",
          "[host][leave_stick]") {
  const drillsim::host::StudyPlan plan = composed_plan();
  REQUIRE(plan.cases.size() == 2);
  drillsim::host::ValidatedSolvers validated;
  (void)drillsim::host::check_plan(plan, drillsim::test::builtin_registry(), &validated);
  REQUIRE(validated.objects.size() == 2);
  for (const auto& points : validated.objects) CHECK((points.size() == 1 && points[0] != nullptr));

  const std::string kept = summary_of(plan, &validated);
  CHECK(run_searches(kept) == std::vector<std::string>{"0", "0"});
  for (const auto& points : validated.objects) CHECK(points[0] == nullptr);  // each taken by its run

  // New objects (a caller that runs without keeping check's): each run searches, and finds the same cycle.
  const std::string fresh = summary_of(plan, nullptr);
  CHECK(run_searches(fresh) == std::vector<std::string>{"1", "1"});
  CHECK(without_run_searches(kept) == without_run_searches(fresh));
}

TEST_CASE("host: a validated leave_stick plan is not taken over other components (monte_carlo searches again)",
          "[host][leave_stick]") {
  // The harmonic amplitude b acts in slip only (eq 4.7), so the stick rule and the holding torque are the same: the
  // fingerprint's slip step is what tells the two apart (leave_stick.cpp).
  const drillsim::host::StudyPlan plan = composed_plan();
  const drillsim::host::StudyPlan other = composed_plan({"bit_rock.harmonic_amplitude=2000.0"});
  drillsim::host::ValidatedSolvers validated;
  (void)drillsim::host::check_plan(plan, drillsim::test::builtin_registry(), &validated);
  const std::string mixed = summary_of(other, &validated);
  CHECK(run_searches(mixed) == std::vector<std::string>{"1", "1"});
  const std::string fresh = summary_of(other, nullptr);
  CHECK(without_run_searches(mixed) == without_run_searches(fresh));
  CHECK(without_run_searches(fresh) != without_run_searches(summary_of(plan, nullptr)));
}
