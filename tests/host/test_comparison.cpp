// [[compare]]: config validation and the L1 / difference arithmetic against hand-computed values.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/random.hpp>
#include <vector>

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

TEST_CASE("comparison z-scores from standard-error columns and the L1 noise floor of N samples", "[host][compare]") {
  // Reference a (Monte Carlo, N = 400): stick_mass 0.5 +- 0.025 and mean 1.0 +- 0.1 in two rows; candidate b
  // (no errors): 0.55 and 1.0, then 0.45 and 1.3. z = (b - a) / se: 2, 0; -2, 3.
  drillsim::ResultStore store;
  store.tables.push_back(Table{"a/s",
                               "",
                               {{"stick_mass", "1", {0.5, 0.5}},
                                {"mean", "m", {1.0, 1.0}},
                                {"samples", "1", {400.0, 400.0}},
                                {"stick_mass_stderr", "1", {0.025, 0.025}},
                                {"mean_stderr", "m", {0.1, 0.1}}}});
  store.tables.push_back(Table{"b/s", "", {{"stick_mass", "1", {0.55, 0.45}}, {"mean", "m", {1.0, 1.3}}}});
  // Densities on 4 cells of width 0.5: p = 0.5 in every cell of both, so sum sqrt(p dx) = 4 sqrt(0.25) = 2 and
  // the floor is sqrt(2 / (pi 400)) 2 = 0.0564.
  const std::vector<double> x = {0.25, 0.75, 1.25, 1.75};
  store.tables.push_back(Table{"a/d", "", {{"x", "1", x}, {"p", "1", {0.5, 0.5, 0.5, 0.5}}}});
  store.tables.push_back(Table{"b/d", "", {{"x", "1", x}, {"p", "1", {0.5, 0.5, 0.5, 0.5}}}});
  drillsim::host::Comparison c{"c", "a", "b", {{"d", "d"}}, {{"s", "s"}}, {}};
  drillsim::host::Json summary = drillsim::host::Json::object();
  drillsim::host::compare_cases(c, store, summary);
  const Table* z = nullptr;
  for (const auto& t : store.tables)
    if (t.name == "comparisons/c/z_s") z = &t;
  REQUIRE(z != nullptr);
  REQUIRE(z->columns.size() == 2);
  CHECK(z->columns[0].name == "stick_mass");
  CHECK(z->columns[0].values[0] == Approx(2.0).epsilon(1e-12));
  CHECK(z->columns[0].values[1] == Approx(-2.0).epsilon(1e-12));
  CHECK(z->columns[1].values[0] == 0.0);
  CHECK(z->columns[1].values[1] == Approx(3.0).epsilon(1e-12));
  const std::string json = summary.dump();
  CHECK(contains(json, "\"max_abs_z_s\""));
  CHECK(contains(json, "\"mean\": 3"));
  const Table* l1 = nullptr;
  for (const auto& t : store.tables)
    if (t.name == "comparisons/c/l1_d") l1 = &t;
  REQUIRE(l1 != nullptr);
  REQUIRE(l1->columns.size() == 3);
  CHECK(l1->columns[0].name == "point");  // one numbering: column "p" is not point_KK, so its position, 0
  CHECK(l1->columns[0].values == std::vector<double>{0.0});
  CHECK(l1->columns[2].name == "l1_noise_floor");
  CHECK(l1->columns[2].values[0] == Approx(std::sqrt(2.0 / (3.14159265358979323846 * 400.0)) * 2.0).epsilon(1e-12));
  CHECK(contains(json, "\"l1_noise_floor_d\""));
}

TEST_CASE("the L1 noise floor is what N Monte Carlo samples of the same density give", "[host][compare]") {
  // An independent check of the floor's formula: histograms of N = 2000 draws of a known 40-cell density
  // against the density itself, averaged over 200 repetitions (counter-based uniforms, inverse CDF of a
  // triangular density on [0, 1]). The mean L1 (0.105) has a standard error of 0.9 % of itself; the formula
  // (0.106) neglects the 1 - p dx factor and the cells with N p dx ~ 1, measured 1 % off. 5 % (about 5 standard
  // errors) still catches a wrong constant (sqrt(2 / pi) missing is 25 %).
  const std::size_t cells = 40, n = 2000, repetitions = 200;
  const double dx = 1.0 / static_cast<double>(cells);
  std::vector<double> centres(cells), p(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    centres[i] = (static_cast<double>(i) + 0.5) * dx;
    p[i] = 2.0 * centres[i];  // density 2 x on [0, 1]; cell mass 2 x_i dx exactly
  }
  double mean_l1 = 0.0;
  for (std::size_t r = 0; r < repetitions; ++r) {
    std::vector<double> counts(cells, 0.0);
    for (std::size_t s = 0; s < n; ++s) {
      const double u = drillsim::uniforms({7, 11, s, r})[0];
      const auto cell = static_cast<std::size_t>(std::sqrt(u) / dx);  // inverse CDF of F(x) = x^2
      counts[std::min(cell, cells - 1)] += 1.0;
    }
    double l1 = 0.0;
    for (std::size_t i = 0; i < cells; ++i) l1 += std::abs(counts[i] / (static_cast<double>(n) * dx) - p[i]) * dx;
    mean_l1 += l1 / static_cast<double>(repetitions);
  }
  drillsim::ResultStore store;
  store.tables.push_back(Table{"a/d", "", {{"x", "1", centres}, {"p", "1", p}}});
  store.tables.push_back(Table{"b/d", "", {{"x", "1", centres}, {"p", "1", p}}});
  store.tables.push_back(Table{"a/s", "", {{"q", "1", {0.0}}, {"samples", "1", {static_cast<double>(n)}}}});
  store.tables.push_back(Table{"b/s", "", {{"q", "1", {0.0}}}});
  drillsim::host::Comparison c{"c", "a", "b", {{"d", "d"}}, {{"s", "s"}}, {}};
  drillsim::host::Json summary = drillsim::host::Json::object();
  drillsim::host::compare_cases(c, store, summary);
  double floor = 0.0;
  for (const auto& t : store.tables)
    if (t.name == "comparisons/c/l1_d") floor = t.columns[2].values[0];
  CAPTURE(mean_l1, floor);
  CHECK(floor == Approx(mean_l1).epsilon(0.05));
}
