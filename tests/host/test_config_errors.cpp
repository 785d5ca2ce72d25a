// One fixture per config error class: each asserts the message names the table, the key and the line.
#include <catch2/catch.hpp>

#include "host/config_fixture.hpp"
#include "support/text_search.hpp"

using drillsim::test::edit;
using drillsim::test::issues_of;
using drillsim::test::small_study;

using drillsim::test::contains;

TEST_CASE("a valid config loads with every default filled", "[host][config]") {
  drillsim::test::TempConfig config(small_study());
  const auto plan = drillsim::host::load_study(config.path(), drillsim::test::builtin_registry(), {}, std::nullopt);
  REQUIRE(plan.cases.size() == 1);
  REQUIRE(plan.cases[0].name == "base");
  const auto& study = plan.cases[0].points[0].study;
  CHECK(study.solver.parameters.integer("samples") == 64);
  CHECK(study.solver.parameters.text("response_dof") == "response");  // a default, filled in
  CHECK(contains(plan.resolved_toml, "response_dof = 'response'"));
  CHECK(contains(plan.resolved_toml, "mass = 1.0"));
  CHECK(plan.seed == 7);
}

TEST_CASE("unknown key: names it, its line and the nearest valid key", "[host][config]") {
  const auto issues = issues_of(edit(small_study(), "damping_ratio = 0.05", "damping_ratoi = 0.05"));
  REQUIRE(issues.size() >= 1);
  const auto& issue = issues[0];
  CHECK(issue.table == "model");
  CHECK(issue.key == "damping_ratoi");
  CHECK(issue.line == 15);
  CHECK(contains(issue.format(), "did you mean 'damping_ratio'?"));
  CHECK(contains(issue.format(), ":15:1: [model] damping_ratoi: unknown key"));
}

TEST_CASE("missing required key: names the key and its documentation", "[host][config]") {
  const auto issues = issues_of(edit(small_study(), "dt = 0.01\n", ""));
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].table == "solver");
  CHECK(issues[0].key == "dt");
  CHECK(issues[0].line == 5);  // the [solver] header
  CHECK(contains(issues[0].message, "missing required key"));
  CHECK(contains(issues[0].message, "a real number in s"));
}

TEST_CASE("wrong type: says what was expected and what was found", "[host][config]") {
  const auto issues = issues_of(edit(small_study(), "samples = 64", "samples = \"many\""));
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].key == "samples");
  CHECK(issues[0].line == 7);
  CHECK(issues[0].column == 11);
  CHECK(contains(issues[0].message, "expected an integer, found a string"));
  const auto real_for_integer = issues_of(edit(small_study(), "samples = 64", "samples = 64.5"));
  REQUIRE(real_for_integer.size() == 1);
  CHECK(contains(real_for_integer[0].message, "expected an integer, found the real number 64.5"));
}

TEST_CASE("out of range: states the rule and the value", "[host][config]") {
  const auto issues = issues_of(edit(small_study(), "damping_ratio = 0.05", "damping_ratio = -0.05"));
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].key == "damping_ratio");
  CHECK(issues[0].line == 15);
  CHECK(contains(issues[0].message, "must satisfy 0 < damping_ratio (found -0.05)"));
  const auto nan = issues_of(edit(small_study(), "damping_ratio = 0.05", "damping_ratio = nan"));
  REQUIRE(nan.size() == 1);
  CHECK(contains(nan[0].message, "finite"));
}

TEST_CASE("invalid choice: lists the choices and the nearest", "[host][config]") {
  const auto issues =
      issues_of(edit(small_study(), "output_points = 10", "output_points = 10\ninitial_state = \"stationry\""));
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].key == "initial_state");
  CHECK(issues[0].line == 11);
  CHECK(contains(issues[0].message, "invalid choice 'stationry' (did you mean 'stationary'?)"));
  CHECK(contains(issues[0].message, "one of: rest, stationary"));
}

TEST_CASE("unknown table and unknown plugin: nearest names", "[host][config]") {
  const auto table = issues_of(edit(small_study(), "[excitation]", "[excitatoin]"));
  REQUIRE(table.size() == 2);  // the misspelled table, and the slot it leaves empty
  bool unknown = false, missing = false;
  for (const auto& issue : table) {
    unknown = unknown || (issue.table == "excitatoin" && contains(issue.message, "did you mean 'excitation'?") &&
                          issue.line == 17);
    missing = missing || (issue.table == "excitation" && contains(issue.message, "missing table [excitation]"));
  }
  CHECK(unknown);
  CHECK(missing);
  const auto plugin = issues_of(edit(small_study(), "plugin = \"white_noise\"", "plugin = \"white_nosie\""));
  REQUIRE(plugin.size() == 1);
  CHECK(plugin[0].table == "excitation");
  CHECK(plugin[0].key == "plugin");
  CHECK(plugin[0].line == 18);
  CHECK(contains(plugin[0].message, "unknown random_input plugin 'white_nosie' (did you mean 'white_noise'?)"));
  CHECK(contains(plugin[0].message, "valid names:"));
}

TEST_CASE("every error is reported at once", "[host][config]") {
  std::string text = edit(small_study(), "damping_ratio = 0.05", "damping_ratio = -1");
  text = edit(text, "samples = 64", "sample = 64");
  text = edit(text, "S0 = 0.01", "S0 = \"big\"");
  const auto issues = issues_of(text);
  CHECK(issues.size() == 3);
}

TEST_CASE("TOML syntax errors are located", "[host][config]") {
  const auto issues = issues_of(edit(small_study(), "samples = 64", "samples = = 64"));
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].line == 7);
  CHECK(contains(issues[0].message, "TOML syntax error"));
}

TEST_CASE("command-line overrides (--set) are typed by the schema and located", "[host][config]") {
  drillsim::test::TempConfig config(small_study());
  const auto& registry = drillsim::test::builtin_registry();
  const auto plan = drillsim::host::load_study(
      config.path(), registry,
      {drillsim::host::parse_override("solver.samples=100"), drillsim::host::parse_override("model.damping_ratio=1"),
       drillsim::host::parse_override("solver.response_unit=rad")},
      std::nullopt);
  const auto& study = plan.cases[0].points[0].study;
  CHECK(study.solver.parameters.integer("samples") == 100);
  CHECK(study.solver.parameters.text("response_unit") == "rad");
  CHECK(study.components[0].parameters.real("damping_ratio") == 1.0);  // integer text, real parameter
  CHECK(contains(plan.resolved_toml, "samples = 100"));

  const auto bad = issues_of(small_study(), {drillsim::host::parse_override("solver.samples=abc")});
  REQUIRE(bad.size() == 1);
  CHECK(bad[0].file == "--set solver.samples=abc");
  CHECK(bad[0].key == "samples");
  CHECK(contains(bad[0].message, "expected an integer, found a string"));
  CHECK_THROWS_AS(drillsim::host::parse_override("samples=3"), drillsim::host::ConfigError);
}

TEST_CASE("cases merge over the base; a changed plugin replaces its table", "[host][config]") {
  const std::string text = small_study() + R"(
[cases.stiff]
model.natural_frequency = 12.0
[cases.coloured.excitation]
plugin = "ornstein_uhlenbeck"
mean = 0.0
std = 1.0
correlation_time = 0.5
)";
  drillsim::test::TempConfig config(text);
  const auto plan = drillsim::host::load_study(config.path(), drillsim::test::builtin_registry(), {}, std::nullopt);
  REQUIRE(plan.cases.size() == 2);
  CHECK(plan.cases[0].name == "stiff");  // file order, not alphabetical
  CHECK(plan.cases[1].name == "coloured");
  CHECK(plan.cases[0].points[0].study.components[0].parameters.real("natural_frequency") == 12.0);
  CHECK(plan.cases[1].points[0].study.components[1].plugin->name == "ornstein_uhlenbeck");
}

TEST_CASE("sweeps cross their axes, first axis slowest", "[host][config]") {
  const std::string text = small_study() + R"(
[sweep]
"model.damping_ratio" = [0.05, 0.1]
"solver.samples" = { from = 10, to = 30, steps = 3 }
)";
  drillsim::test::TempConfig config(text);
  const auto plan = drillsim::host::load_study(config.path(), drillsim::test::builtin_registry(), {}, std::nullopt);
  REQUIRE(plan.cases[0].points.size() == 6);
  CHECK(plan.cases[0].points[1].numeric[0].second == 0.05);
  CHECK(plan.cases[0].points[1].numeric[1].second == 20.0);
  CHECK(plan.cases[0].points[3].numeric[0].second == 0.1);
  const auto bad = issues_of(small_study() + "\n[sweep]\n\"model.damping_ratio\" = [0.05, -1.0]\n");
  REQUIRE(bad.size() == 1);
  CHECK(bad[0].key == "damping_ratio");
  CHECK(contains(bad[0].message, "found -1"));
}
