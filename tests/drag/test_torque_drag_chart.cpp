// The torque-and-drag chart, the buckling table at element ends and the trajectory views (issue 17, item 1).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "drag/drag_test_support.hpp"
#include "engines/well/torque_drag_setup.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using drillsim::test::make_plugin;

constexpr double chart_pi = 3.14159265358979323846;

struct ChartRun {
  std::shared_ptr<Solver> solver;
  std::unique_ptr<FakeStudyContext> context;
  Status status;
};

ChartRun run_chart(const std::map<std::string, Value>& given) {
  ParameterSet p;
  for (const ParamSpec& spec : torque_drag::torque_drag_schema()) {
    auto it = given.find(spec.name);
    if (it != given.end())
      p.set(spec.name, it->second);
    else if (!spec.required)
      p.set(spec.name, spec.default_value);
  }
  ChartRun r;
  r.solver = make_plugin<Solver>("torque_drag", given);
  r.context = std::make_unique<FakeStudyContext>(p, std::vector<std::pair<std::string, std::shared_ptr<Plugin>>>{
                                                        {"model", make_plugin<DragModel>("soft_string")}});
  r.status = r.solver->run(*r.context);
  return r;
}

const std::vector<double>& chart_column(const Table& t, const std::string& name) {
  for (const Column& c : t.columns)
    if (c.name == name) return c.values;
  FAIL("table '" << t.name << "' has no column '" << name << "'");
  static const std::vector<double> none;
  return none;
}

const Plot* chart_plot(const CapturingSink& sink, const std::string& name) {
  for (const Plot& p : sink.plots)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace

TEST_CASE("torque-and-drag chart: every operation at every element end, buckling limits and intervals", "[drag]") {
  const ChartRun r = run_chart(seed_solver_parameters(
      {{"operations", std::vector<std::string>{"hoisting", "lowering", "rotating_off_bottom", "rotating_on_bottom"}},
       {"weight_on_bit", 250e3},
       {"torque_on_bit", 5e3}}));
  REQUIRE(r.status.is_ok());
  const CapturingSink& sink = r.context->sink;
  const auto& s = sink.scalars;
  const std::size_t n = static_cast<std::size_t>(s.at("elements_1"));
  const Table* chart = sink.table_named("torque_drag_chart");
  REQUIRE(chart != nullptr);
  const auto& md = chart_column(*chart, "measured_depth");
  REQUIRE(md.size() == 2 * n);  // both ends of every element
  CHECK(md.front() == 0.0);
  CHECK(md.back() == 1700.0);
  for (std::size_t j = 1; j + 1 < md.size(); j += 2) CHECK(md[j] == md[j + 1]);  // an element's end, the next's top
  // kN, surface first, equal to the summary and to each operation's profile table at the same stations.
  CHECK(chart_column(*chart, "tension_hoisting").front() == s.at("hookload_surface_N") / 1e3);
  CHECK(chart_column(*chart, "tension_lowering").front() == s.at("slackoff_surface_N") / 1e3);
  CHECK(chart_column(*chart, "torque_rotating_on_bottom").front() == s.at("torque_drilling_surface_Nm") / 1e3);
  CHECK(chart_column(*chart, "tension_rotating_on_bottom").back() == -250.0);
  CHECK(chart_column(*chart, "torque_rotating_on_bottom").back() == 5.0);
  CHECK(chart_column(*chart, "tension_hoisting").back() == 0.0);
  const Table* profile = sink.table_named("lowering_profile");
  REQUIRE(profile != nullptr);
  const auto& profile_md = chart_column(*profile, "measured_depth");
  const auto& profile_force = chart_column(*profile, "axial_force_deterministic");
  REQUIRE(profile_md.size() == n + 1);
  for (std::size_t node = 0; node <= n; ++node) {
    const std::size_t row = node == 0 ? 0 : 2 * node - 1;
    CHECK(md[row] == profile_md[node]);
    CHECK(chart_column(*chart, "tension_lowering")[row] == profile_force[node] / 1e3);
  }
  // The collar (200 m, vertical, at the bit): Lubinski 2.55 and Wu-Juvkam-Wold 5.55 (EI w^2)^(1/3), closed form.
  const double ei = 207e9 * chart_pi / 64.0 * (std::pow(0.2286, 4) - std::pow(0.0762, 4));
  const double w = (1.0 - 1300.0 / 7850.0) * 7850.0 * 9.80665 * chart_pi / 4.0 * (0.2286 * 0.2286 - 0.0762 * 0.0762);
  const double f_sin = 2.55 * std::cbrt(ei * w * w), f_hel = 5.55 * std::cbrt(ei * w * w);
  CHECK(chart_column(*chart, "sinusoidal_limit").back() == Approx(-f_sin / 1e3).epsilon(1e-12));
  CHECK(chart_column(*chart, "helical_limit").back() == Approx(-f_hel / 1e3).epsilon(1e-12));
  // Drilling with 250 kN buckles the collar sinusoidally from the bit up to where w z = 250 kN - F_sin.
  const Table* shaded = sink.table_named("torque_drag_chart_buckled");
  REQUIRE(shaded != nullptr);
  CHECK(chart_column(*shaded, "bottom_0").front() == Approx(1700.0).epsilon(1e-14));
  CHECK(chart_column(*shaded, "top_0").front() == Approx(1700.0 - (250e3 - f_sin) / w).epsilon(1e-10));
  // The rectangles span the chart's tension range, down to the deepest limit.
  const auto& span = chart_column(*shaded, "tension_span");
  const auto& helical = chart_column(*chart, "helical_limit");
  CHECK(span[0] == *std::min_element(helical.begin(), helical.end()));
  CHECK(span[1] == s.at("hookload_surface_N") / 1e3);

  const Plot* tension = chart_plot(sink, "torque_drag_tension");
  REQUIRE(tension != nullptr);
  CHECK(tension->series.size() == 1 + 4 + 2);  // one buckled interval, four operations, two limits
  CHECK(tension->series.front().style == SeriesStyle::band);
  CHECK(tension->series.back().y == "measured_depth");  // depth on the y axis (drawn downward)
  const Plot* torque = chart_plot(sink, "torque_drag_torque");
  REQUIRE(torque != nullptr);
  CHECK(torque->series.size() == 1 + 2);  // the interval and the two rotating operations
  CHECK(torque->x_label == "torque (kN m)");
}

TEST_CASE("buckling table at element ends: the ends of a one-element lateral are in it", "[drag]") {
  // The seed's layout (one element per straight section): slack-off compresses the 300 m hold.
  const ChartRun r = run_chart(seed_solver_parameters({{"operations", std::vector<std::string>{"lowering"}}}));
  REQUIRE(r.status.is_ok());
  const Table* t = r.context->sink.table_named("buckling_lowering");
  REQUIRE(t != nullptr);
  const std::size_t n = static_cast<std::size_t>(r.context->sink.scalars.at("elements_1"));
  const auto& md = chart_column(*t, "measured_depth");
  REQUIRE(md.size() == 2 * n);
  CHECK(md.front() == 0.0);
  CHECK(md.back() == 1700.0);
  const Table* profile = r.context->sink.table_named("lowering_profile");
  REQUIRE(profile != nullptr);
  const auto& force = chart_column(*profile, "axial_force_deterministic");
  const auto& compression = chart_column(*t, "compression");
  for (std::size_t node = 0; node <= n; ++node) CHECK(compression[node == 0 ? 0 : 2 * node - 1] == -force[node]);
  // Both rows of an element carry its critical load.
  const auto& critical = chart_column(*t, "critical_sinusoidal");
  for (std::size_t j = 0; j < md.size(); j += 2) CHECK(critical[j] == critical[j + 1]);
}

TEST_CASE("trajectory: vertical section on the closure azimuth, and a plan view", "[drag]") {
  const ChartRun r = run_chart(seed_solver_parameters({{"s_well_azimuth", 90.0}}));
  REQUIRE(r.status.is_ok());
  const Table* t = r.context->sink.table_named("trajectory");
  REQUIRE(t != nullptr);
  const auto& east = chart_column(*t, "east");
  const auto& north = chart_column(*t, "north");
  const auto& section = chart_column(*t, "vertical_section");
  // S-well to the east: the closure azimuth is 90 deg, the section is the easting.
  for (std::size_t j = 0; j < east.size(); ++j) {
    CHECK(std::fabs(north[j]) < 1e-9);
    CHECK(section[j] == Approx(east[j]).margin(1e-9));
  }
  // Build 45 deg at 3 deg/30 m (R = 572.96 m), hold 300 m, drop back: 2 R (1 - cos 45) + 300 sin 45 east.
  const double radius = 30.0 / (3.0 * chart_pi / 180.0);
  CHECK(section.back() ==
        Approx(2.0 * radius * (1.0 - std::cos(chart_pi / 4)) + 300.0 * std::sin(chart_pi / 4)).epsilon(1e-12));
  const Plot* plan = chart_plot(r.context->sink, "trajectory_plan");
  REQUIRE(plan != nullptr);
  CHECK(plan->series.front().x == "east");
  CHECK(plan->series.front().y == "north");
  const Plot* vertical = chart_plot(r.context->sink, "trajectory");
  REQUIRE(vertical != nullptr);
  CHECK(vertical->series.front().y == "true_vertical_depth");
}

TEST_CASE("hole sections: friction per section, the shoe an element end, bad tables named", "[drag]") {
  auto hole = [](double bottom, double friction) {
    ParameterSet h;
    h.set("label", std::string("casing"));
    h.set("bottom_md", bottom);
    h.set("friction", friction);
    return h;
  };
  const ChartRun plain = run_chart(seed_solver_parameters());
  const ChartRun same = run_chart(seed_solver_parameters({{"hole", std::vector<ParameterSet>{hole(800.0, 0.22)}}}));
  REQUIRE(plain.status.is_ok());
  REQUIRE(same.status.is_ok());
  // The shoe at 800 m cuts the straight hold in two: one more element, the same loads (a straight element's
  // balance is exact), whatever friction the cased hole has when it equals the open hole's.
  CHECK(same.context->sink.scalars.at("elements_1") == plain.context->sink.scalars.at("elements_1") + 1);
  CHECK(same.context->sink.scalars.at("hookload_surface_N") ==
        Approx(plain.context->sink.scalars.at("hookload_surface_N")).epsilon(1e-14));
  // Frictionless casing above the shoe: between the static load and the fully rubbing string.
  const ChartRun cased = run_chart(seed_solver_parameters({{"hole", std::vector<ParameterSet>{hole(800.0, 0.0)}}}));
  REQUIRE(cased.status.is_ok());
  const double h = cased.context->sink.scalars.at("hookload_surface_N");
  CHECK(h < plain.context->sink.scalars.at("hookload_surface_N"));
  CHECK(h > plain.context->sink.scalars.at("static_hookload_surface_N"));
  // All hole friction 0 down to TD: the static load exactly.
  const ChartRun all =
      run_chart(seed_solver_parameters({{"friction", 0.3}, {"hole", std::vector<ParameterSet>{hole(1700.0, 0.0)}}}));
  REQUIRE(all.status.is_ok());
  CHECK(all.context->sink.scalars.at("hookload_surface_N") ==
        Approx(all.context->sink.scalars.at("static_hookload_surface_N")).epsilon(1e-14));
  CHECK_THROWS_WITH(
      make_plugin<Solver>(
          "torque_drag",
          seed_solver_parameters({{"hole", std::vector<ParameterSet>{hole(800.0, 0.2), hole(700.0, 0.2)}}})),
      Catch::Contains("solver.hole[1].bottom_md = 700: the rule is deeper than the section above (800 m)"));
  CHECK_THROWS_WITH(make_plugin<Solver>(
                        "torque_drag", seed_solver_parameters({{"strategy", std::string("random_friction")},
                                                               {"hole", std::vector<ParameterSet>{hole(800.0, 0.2)}}})),
                    Catch::Contains("solver.hole: friction per hole section applies to the deterministic profile"));
}

TEST_CASE("trajectory: a 3-D view of north, east and TVD, with an azimuth turn visible", "[drag]") {
  // Vertical 300 m, build to 40 deg heading north, turn to azimuth 90 deg (east) at 3 deg/30 m, hold 300 m:
  // a path no single vertical section shows.
  auto section = [](const std::string& type, std::map<std::string, double> values) {
    ParameterSet s;
    s.set("type", type);
    for (const auto& [key, value] : values) s.set(key, value);
    return s;
  };
  const std::vector<ParameterSet> well = {
      section("vertical", {{"length", 300.0}}),
      section("build", {{"rate", 3.0}, {"to_inclination", 40.0}, {"azimuth", 0.0}}),
      section("turn", {{"rate", 3.0}, {"to_azimuth", 90.0}}),
      section("hold", {{"length", 300.0}}),
  };
  const ChartRun r = run_chart(seed_solver_parameters({{"trajectory", std::string("sections")}, {"well", well}}));
  REQUIRE(r.status.is_ok());
  const Table* t = r.context->sink.table_named("trajectory");
  REQUIRE(t != nullptr);
  const Plot* view = chart_plot(r.context->sink, "trajectory_3d");
  REQUIRE(view != nullptr);
  REQUIRE(view->series.size() == 1);
  const PlotSeries& path = view->series.front();
  CHECK(path.table == "trajectory");
  CHECK(path.x == "east");
  CHECK(path.y == "north");
  CHECK(path.style == SeriesStyle::line);
  CHECK(path.y_high == "true_vertical_depth");  // a line's third column: z, drawn downward by the writer (a depth)
  // One point per element node, surface first.
  const auto& east = chart_column(*t, path.x);
  const auto& north = chart_column(*t, path.y);
  const auto& tvd = chart_column(*t, path.y_high);
  CHECK(east.size() == static_cast<std::size_t>(r.context->sink.scalars.at("elements_1")) + 1);
  CHECK(tvd.front() == 0.0);
  // The turn shows: the path heads north in the build, then east; the east range is hundreds of metres.
  const auto [east_low, east_high] = std::minmax_element(east.begin(), east.end());
  const auto [north_low, north_high] = std::minmax_element(north.begin(), north.end());
  CHECK(*east_high - *east_low > 200.0);
  CHECK(*north_high - *north_low > 200.0);
  CHECK(*east_low > -1e-9);
  // At the bottom the hold heads due east at 40 deg: the last element gains east and TVD, not north.
  const std::size_t n = east.size();
  const double de = east[n - 1] - east[n - 2], dn = north[n - 1] - north[n - 2], dz = tvd[n - 1] - tvd[n - 2];
  CHECK(std::fabs(dn) < 1e-9 * std::hypot(de, dz));
  CHECK(std::atan2(de, dz) == Approx(40.0 * chart_pi / 180.0).epsilon(1e-12));
}
