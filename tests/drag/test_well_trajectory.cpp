// Well trajectory: section builder, minimum curvature, survey files (issue 3, item 1).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "drag/drag_test_support.hpp"
#include "engines/well/survey.hpp"
#include "engines/well/torque_drag_setup.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using Catch::Matchers::Contains;

// Seed 6.5.1: 3 deg/30 m is a radius of 30 / (3 pi / 180) = 572.958 m.
const double radius = 30.0 / (3.0 * deg);

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("drillsim_drag_" + name);
  std::ofstream(path) << text;
  return path.string();
}

/// TVD by integrating cos(inclination) along each arc with Simpson's rule (independent of the ratio factor;
/// per arc, because the curvature jumps at the stations).
double integrated_tvd(const well::Trajectory& t) {
  const int n = 2000;
  double tvd = 0.0;
  for (std::size_t k = 0; k < t.segment_count(); ++k) {
    const double top = t.stations()[k].measured_depth, bottom = t.stations()[k + 1].measured_depth;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      sum += w * t.at(top + (bottom - top) * i / n, k).tangent[2];
    }
    tvd += sum * (bottom - top) / n / 3.0;
  }
  return tvd;
}

/// A 3-D well: build, hold, a turn across north (350 -> 20 deg azimuth) while building, hold, drop and turn.
std::vector<well::Station> turning_well() {
  std::vector<well::SectionSpec> s(7);
  s[0] = {"well[0]", well::SectionType::vertical, 250.0};
  s[1] = {"well[1]", well::SectionType::build, unset, 2.5, unset, 30.0, unset, 350.0};
  s[2] = {"well[2]", well::SectionType::hold, 200.0};
  s[3] = {"well[3]", well::SectionType::turn, unset, 3.0, unset, 55.0, 20.0};
  s[4] = {"well[4]", well::SectionType::hold, 150.0};
  s[5] = {"well[5]", well::SectionType::turn, unset, unset, 800.0, 25.0, 300.0};
  s[6] = {"well[6]", well::SectionType::hold, 300.0};
  return well::build_sections(s);
}

TEST_CASE("the section builder produces the seed's S-well exactly", "[drag]") {
  const auto stations = s_well_stations();
  REQUIRE(stations.size() == 6);
  const double md[6] = {0, 300, 750, 1050, 1500, 1700};
  const double inclination[6] = {0, 0, 45, 45, 0, 0};
  for (int k = 0; k < 6; ++k) {
    CHECK(stations[k].measured_depth == md[k]);  // exact: 45 deg at 3 deg/30 m is 450 m
    CHECK(stations[k].inclination == Approx(inclination[k] * deg).margin(1e-15));
    CHECK(stations[k].azimuth == 0.0);
  }
  const well::Trajectory t(stations, "s-well");
  // Analytic geometry of the S: two arcs of radius R through 45 deg and a 300 m tangent at 45 deg.
  const double s45 = std::sin(45 * deg), c45 = std::cos(45 * deg);
  const double tvd = 300 + 2 * radius * s45 + 300 * c45 + 200;
  const double displacement = 2 * radius * (1 - c45) + 300 * s45;
  const well::PathPoint end = t.at(1700.0);
  CHECK(end.true_vertical_depth == Approx(tvd).epsilon(1e-13));
  CHECK(end.north == Approx(displacement).epsilon(1e-13));
  CHECK(std::fabs(end.east) < 1e-12);
  // Mid-build: 22.5 deg after 225 m of arc.
  const well::PathPoint mid = t.at(525.0);
  CHECK(well::inclination_of(mid.tangent) == Approx(22.5 * deg).epsilon(1e-13));
  CHECK(mid.true_vertical_depth == Approx(300 + radius * std::sin(22.5 * deg)).epsilon(1e-13));
  CHECK(mid.north == Approx(radius * (1 - std::cos(22.5 * deg))).epsilon(1e-12));
}

TEST_CASE("sections given as a radius or as tables match the rate form", "[drag]") {
  std::vector<well::SectionSpec> s(5);
  s[0] = {"w0", well::SectionType::vertical, 300.0};
  s[1] = {"w1", well::SectionType::build, unset, unset, radius, 45.0};
  s[2] = {"w2", well::SectionType::hold, 300.0};
  s[3] = {"w3", well::SectionType::drop, unset, unset, radius, 0.0};
  s[4] = {"w4", well::SectionType::vertical, 200.0};
  const auto by_radius = well::build_sections(s);
  const auto by_rate = s_well_stations();
  for (std::size_t k = 0; k < by_rate.size(); ++k) {
    CHECK(by_radius[k].measured_depth == Approx(by_rate[k].measured_depth).epsilon(1e-14));
    CHECK(by_radius[k].inclination == Approx(by_rate[k].inclination).margin(1e-15));
  }
  // The solver's [[solver.well]] tables go through section_specs.
  std::vector<ParameterSet> tables(2);
  tables[0].set("type", std::string("vertical"));
  tables[0].set("length", 100.0);
  tables[1].set("type", std::string("build"));
  tables[1].set("rate", 2.0);
  tables[1].set("to_inclination", 10.0);
  const auto specs = torque_drag::section_specs(tables);
  REQUIRE(specs.size() == 2);
  CHECK(specs[1].label == "solver.well[1]");
  CHECK(well::build_sections(specs).back().measured_depth == 250.0);
}

TEST_CASE("a turn across north is the short way round: 359 -> 1 deg turns 2 deg", "[drag]") {
  std::vector<well::SectionSpec> s(4);
  s[0] = {"w0", well::SectionType::build, unset, unset, 1000.0, 90.0, unset, 359.0};
  s[1] = {"w1", well::SectionType::hold, 100.0};
  s[2] = {"w2", well::SectionType::turn, unset, 2.0, unset, unset, 1.0};  // 2 deg/30 m, horizontal
  s[3] = {"w3", well::SectionType::hold, 100.0};
  const auto stations = well::build_sections(s);
  const double turn_length = stations[3].measured_depth - stations[2].measured_depth;
  CHECK(turn_length == Approx(30.0).epsilon(1e-12));  // a 2 deg dogleg at 2 deg/30 m, not 358 deg
  CHECK(stations[3].azimuth == Approx(1.0 * deg).epsilon(1e-12));
  const well::Trajectory t(stations, "turn");
  // Mid-turn the hole points due north; the arc stays horizontal.
  const well::PathPoint mid = t.at(stations[2].measured_depth + 15.0);
  CHECK(std::fabs(well::wrap_angle(well::azimuth_of(mid.tangent, -1.0))) < 1e-12);
  CHECK(std::fabs(mid.tangent[2]) < 1e-14);
  // The drag model sees dphi = +2 deg, not -358 deg.
  Case c(stations, {{"s", "pipe", 0.127, 0.095, unset, unset}}, 30.0, false);
  drag::ElementTerms terms;
  REQUIRE(drag::element_terms(c.geometry, load_of(DragOperation::hoisting), {}, terms).is_ok());
  bool found = false;
  for (std::size_t e = 0; e < c.elements.count; ++e)
    if (c.elements.kind[e] == well::ElementKind::curved &&
        c.elements.md_upper[e] >= stations[2].measured_depth - 1e-9) {
      // Elements run from the bit up: upper azimuth is the smaller one, so dphi = upper - lower = -2 deg.
      CHECK(terms.lateral[e] == Approx(-2.0 * deg).epsilon(1e-12));
      found = true;
    }
  CHECK(found);
}

TEST_CASE("minimum curvature positions of a 3-D turning well match an independent integration", "[drag]") {
  const well::Trajectory t(turning_well(), "3d");
  const double td = t.total_depth();
  CHECK(t.at(td).true_vertical_depth == Approx(integrated_tvd(t)).epsilon(1e-12));
  // Inclination and azimuth are continuous across every station.
  for (std::size_t k = 1; k + 1 < t.stations().size(); ++k) {
    const double md = t.stations()[k].measured_depth;
    const auto above = t.at(md, k - 1), below = t.at(md, k);
    CHECK(well::dogleg(above.tangent, below.tangent) < 1e-12);
    CHECK(above.true_vertical_depth == Approx(below.true_vertical_depth).epsilon(1e-14));
  }
}

TEST_CASE("survey files: header, comments, separators and a tie-in at the surface", "[drag]") {
  const std::string path = temp_file("good.csv",
                                     "# a comment\n"
                                     "MD,Inc,Azi\n"
                                     "100, 0, 0\n"
                                     "\n"
                                     "400;10;-10\n"
                                     "700 20 370 extra columns ignored\n");
  const auto stations = well::read_survey_csv(path);
  REQUIRE(stations.size() == 4);  // tie-in at MD 0 added
  CHECK(stations[0].measured_depth == 0.0);
  CHECK(stations[2].azimuth == Approx(350.0 * deg).epsilon(1e-14));  // -10 deg wraps to 350
  CHECK(stations[3].azimuth == Approx(10.0 * deg).epsilon(1e-14));   // 370 deg wraps to 10
  CHECK(stations[3].inclination == Approx(20.0 * deg).epsilon(1e-14));
}

TEST_CASE("survey round trip: sections -> survey CSV -> read back gives the same hook load to 1e-9", "[drag]") {
  for (const auto& stations : {s_well_stations(), turning_well()}) {
    const std::string path = temp_file("roundtrip.csv", "");
    well::write_survey_csv(path, stations);
    const auto back = well::read_survey_csv(path);
    REQUIRE(back.size() == stations.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      CHECK(back[k].measured_depth == Approx(stations[k].measured_depth).epsilon(1e-15));
      CHECK(back[k].inclination == Approx(stations[k].inclination).margin(1e-15));
      CHECK(back[k].azimuth == Approx(stations[k].azimuth).margin(1e-14));
    }
    const auto model = drillsim::test::make_plugin<DragModel>("soft_string");
    for (DragOperation op : {DragOperation::hoisting, DragOperation::lowering, DragOperation::rotating_off_bottom}) {
      const Case a(stations, seed_string_specs(), 30.0, false), b(back, seed_string_specs(), 30.0, false);
      REQUIRE(a.elements.count == b.elements.count);
      const Profile pa = profile(*model, a, load_of(op), 0.25), pb = profile(*model, b, load_of(op), 0.25);
      CHECK(std::fabs(pa.surface() - pb.surface()) <= 1e-9 * std::fabs(pa.surface()));
      CHECK(std::fabs(pa.surface_torque() - pb.surface_torque()) <=
            1e-9 * std::max(1.0, std::fabs(pa.surface_torque())));
    }
  }
}

TEST_CASE("bad survey rows give an error naming the file and line", "[drag]") {
  struct Bad {
    const char* name;
    const char* text;
    const char* expect;
  };
  const Bad cases[] = {
      {"md.csv", "md,inc,azi\n0,0,0\n300,0,0\n300,5,0\n", ":4: measured depth 300 m does not increase (line 3"},
      {"md2.csv", "0,0,0\n300,0,0\n200,5,0\n", ":3: measured depth 200 m does not increase"},
      {"inc.csv", "0,0,0\n100,190,0\n", ":2: inclination 190 deg is outside [0, 180]"},
      {"neg.csv", "0,0,0\n100,-1,0\n", ":2: inclination -1 deg is outside [0, 180]"},
      {"nan.csv", "0,0,0\n100,nan,0\n", ":2: column 2 (inclination (deg)) is nan (rule: a finite number)"},
      {"missing.csv", "0,0,0\n100,5\n",
       ":2: expected 3 columns (measured depth m, inclination deg, azimuth deg), found 2"},
      {"empty.csv", "0,0,0\n100,,5\n", ":2: column 2 (inclination (deg)) is empty"},
      {"text.csv", "0,0,0\n100,five,5\n", ":2: column 2 (inclination (deg)) 'five' is not a number"},
      {"negmd.csv", "-5,0,0\n100,5,5\n", ":1: measured depth -5 m is negative"},
      {"none.csv", "# nothing\n", "no survey rows"},
  };
  for (const Bad& b : cases) {
    const std::string path = temp_file(b.name, b.text);
    INFO(b.name);
    CHECK_THROWS_WITH(well::read_survey_csv(path), Contains(path) && Contains(b.expect));
  }
  CHECK_THROWS_WITH(well::read_survey_csv("/nonexistent/survey.csv"), Contains("/nonexistent/survey.csv: cannot open"));
}

TEST_CASE("bad sections give an error naming the section and key", "[drag]") {
  auto build = [](std::vector<well::SectionSpec> s) { return well::build_sections(s); };
  CHECK_THROWS_WITH(build({{"solver.well[0]", well::SectionType::hold, -5.0}}),
                    Contains("solver.well[0].length = -5") && Contains("0 < length"));
  CHECK_THROWS_WITH(build({{"solver.well[0]", well::SectionType::build, unset, 3.0, 500.0, 30.0}}),
                    Contains("solver.well[0]") && Contains("exactly one of 'rate'"));
  CHECK_THROWS_WITH(build({{"solver.well[0]", well::SectionType::build, unset, -3.0, unset, 30.0}}),
                    Contains("solver.well[0].rate = -3"));
  CHECK_THROWS_WITH(build({{"w0", well::SectionType::build, unset, 3.0, unset, 30.0},
                           {"solver.well[1]", well::SectionType::drop, unset, 3.0, unset, 40.0}}),
                    Contains("solver.well[1].to_inclination = 40") && Contains("< the inclination at the top"));
  CHECK_THROWS_WITH(build({{"w0", well::SectionType::build, unset, 3.0, unset, 30.0},
                           {"solver.well[1]", well::SectionType::vertical, 100.0}}),
                    Contains("solver.well[1]") && Contains("inclination 30 deg"));
  CHECK_THROWS_WITH(build({{"solver.well[0]", well::SectionType::build, unset, 3.0, unset, 190.0}}),
                    Contains("solver.well[0].to_inclination = 190"));
}

}  // namespace
