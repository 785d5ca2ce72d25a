// [[compare]]: config validation and the L1 / difference arithmetic against hand-computed values.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "comparison.hpp"
#include "host/config_fixture.hpp"
#include "study_runner.hpp"
#include "support/text_search.hpp"

using drillsim::test::contains;

namespace {

using drillsim::Table;

std::string with_cases(const std::string& compare) {
  return drillsim::test::small_study() + R"(
[cases.one]
solver.samples = 32

[cases.two]
solver.samples = 48
)" + compare;
}

using drillsim::test::issues_of;

}  // namespace

TEST_CASE("[[compare]] loads, and is kept in the resolved config", "[host][compare]") {
  drillsim::test::TempConfig config(with_cases(R"(
[[compare]]
name = "two_vs_one"
cases = ["one", "two"]
densities = [["final_density", "final_density"]]
)"));
  const auto plan = drillsim::host::load_study(config.path(), drillsim::test::builtin_registry(), {}, std::nullopt);
  REQUIRE(plan.comparisons.size() == 1);
  CHECK(plan.comparisons[0].reference == "one");
  CHECK(plan.comparisons[0].candidate == "two");
  REQUIRE(plan.comparisons[0].densities.size() == 1);
  CHECK(contains(plan.resolved_toml, "[[compare]]"));
}

TEST_CASE("[[compare]] errors name the key, the line and the nearest case", "[host][compare]") {
  const std::string text = with_cases(R"(
[[compare]]
name = "x"
cases = ["one", "tow"]
densites = [["a", "b"]]
)");
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("\"tow\"")), '\n');
  const auto issues = issues_of(text);
  REQUIRE(issues.size() == 3);
  std::string all;
  for (const auto& issue : issues) all += issue.format() + "\n";
  CHECK(contains(all, "[compare] cases: no case named 'tow' (did you mean 'two'?)"));
  CHECK(contains(all, "[compare] densites: unknown key (did you mean 'densities'?"));
  CHECK(contains(all, "a comparison needs densities, statistics or maps"));
  CHECK(contains(all, ":" + std::to_string(line) + ":"));  // the line of the misspelled case

  const auto no_cases = issues_of(drillsim::test::small_study() +
                                  "\n[[compare]]\nname = \"x\"\ncases = [\"a\", \"b\"]\n"
                                  "statistics = [[\"t\", \"t\"]]\n");
  REQUIRE(!no_cases.empty());
  CHECK(contains(no_cases[0].format(), "(the study has no [cases])"));
}

TEST_CASE("comparison arithmetic: L1 of two box densities and row differences", "[host][compare]") {
  // Reference: uniform on [0, 1); candidate: uniform on [0.5, 1.5); cells 0.25 wide. L1 = 0.5 + 0.5 = 1.
  const std::vector<double> x = {0.125, 0.375, 0.625, 0.875, 1.125, 1.375};
  drillsim::ResultStore store;
  store.tables.push_back(
      Table{"a/d", "", {{"x", "1", x}, {"p", "1", {1, 1, 1, 1, 0, 0}}, {"q", "1", {0, 0, 0, 0, 0, 4}}}});
  store.tables.push_back(
      Table{"b/d", "", {{"x", "1", x}, {"p", "1", {0, 0, 1, 1, 1, 1}}, {"q", "1", {0, 0, 0, 0, 0, 4}}}});
  store.tables.push_back(Table{"a/s", "", {{"mean", "m", {1.0, 2.0}}, {"std", "m", {0.5, 0.5}}}});
  store.tables.push_back(Table{"b/s", "", {{"mean", "m", {1.25, 1.5}}, {"std", "m", {0.5, 0.75}}}});
  // Two maps, one per case, and the plots drawing them: one colour scale, the range of both.
  store.arrays.push_back({"a/map/t1", "1", "", {1, 2}, {}, {0.0, 2.0}, {}});
  store.arrays.push_back({"b/map/t1", "1", "", {1, 2}, {}, {1.0, 5.0}, {}});
  for (const char* name : {"a/map/t1", "b/map/t1"}) {
    drillsim::Plot plot;
    plot.map_array = name;
    store.plots.push_back(plot);
  }
  drillsim::host::Comparison c{"c", "a", "b", {{"d", "d"}}, {{"s", "s"}}, {{"map/*", "map/*"}}};
  drillsim::host::Json summary = drillsim::host::Json::object();
  drillsim::host::compare_cases(c, store, summary);
  const std::string json = summary.dump();
  CHECK(contains(json, "\"p\": 1"));
  CHECK(contains(json, "\"q\": 0"));
  CHECK(contains(json, "\"max\": 1"));
  CHECK(contains(json, "\"mean\": 0.5"));  // largest |b - a| over the rows
  CHECK(contains(json, "\"std\": 0.25"));
  for (const auto& plot : store.plots)
    if (!plot.map_array.empty()) {
      CHECK(plot.colour_min == 0.0);
      CHECK(plot.colour_max == 5.0);
    }

  drillsim::host::Comparison missing{"m", "a", "b", {{"nope", "d"}}, {}, {}};
  try {
    drillsim::host::compare_cases(missing, store, summary);
    FAIL("a missing table was accepted");
  } catch (const drillsim::host::RunError& error) {
    CHECK(contains(error.what(), "case 'a' wrote no table 'nope' (it wrote: d, s)"));
  }
}
