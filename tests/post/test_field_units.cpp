// [study] units = "field" end to end (docs/units.md): the ch6 study written in field units runs the same SI
// computation as the SI config (to 1e-9 relative), check refuses what is ambiguous, the resolved config reruns,
// the CSVs and summary.json's display block are in field units, and surveys name their units in the header.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "display_units.hpp"
#include "engines/well/survey.hpp"
#include "host/config_fixture.hpp"
#include "study_runner.hpp"

using namespace drillsim;
using Catch::Contains;

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string config_text(const std::string& name) {
  return read_text(std::string(DRILLSIM_SOURCE_DIR) + "/configs/" + name);
}

host::RunOutcome run_in_memory(const std::filesystem::path& file, const std::vector<host::Override>& overrides) {
  const host::StudyPlan plan = host::load_study(file, test::builtin_registry(), overrides, std::nullopt);
  host::RunOptions options;
  options.threads = 1;
  options.quiet = true;
  options.publish = false;
  return host::run_study(plan, test::builtin_registry(), options);
}

/// Every number of a JSON text in order, and the text with each number replaced by '#' (its structure).
std::vector<double> numbers_of(const std::string& json, std::string& structure) {
  static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
  std::vector<double> out;
  structure.clear();
  std::size_t last = 0;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), number); it != std::sregex_iterator(); ++it) {
    const auto at = static_cast<std::size_t>(it->position());
    // a digit inside a key ("point_05", "hookload_surface_N") belongs to the structure
    if (at > 0 && (std::isalnum(static_cast<unsigned char>(json[at - 1])) || json[at - 1] == '_')) continue;
    structure += json.substr(last, at - last) + "#";
    last = at + static_cast<std::size_t>(it->length());
    out.push_back(std::stod(it->str()));
  }
  structure += json.substr(last);
  return out;
}

bool close(double a, double b, double scale) {
  return std::fabs(a - b) <= 1e-9 * std::max({std::fabs(a), std::fabs(b), scale});
}

}  // namespace

TEST_CASE("field units: the ch6 study in ft, in, ppg, klbf gives the SI config's results to 1e-9", "[post][units]") {
  const std::string root = std::string(DRILLSIM_SOURCE_DIR) + "/configs/";
  const std::vector<host::Override> reduced = {{"solver.samples", "200"}};
  const host::RunOutcome si = run_in_memory(root + "ch6_hoisting_drag.toml", reduced);
  const host::RunOutcome field = run_in_memory(root + "ch6_hoisting_drag_field_units.toml", reduced);
  std::string si_structure, field_structure;
  const std::vector<double> a = numbers_of(si.summary_json, si_structure);
  const std::vector<double> b = numbers_of(field.summary_json, field_structure);
  REQUIRE(si_structure == field_structure);  // the same SI keys, in the same order
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 80);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differing += close(a[i], b[i], 1e-6) ? 0 : 1;
  CHECK(differing == 0);
  // The arrays behind the plots too, column by column (scale: the column's largest value).
  REQUIRE(si.store.tables.size() == field.store.tables.size());
  std::size_t columns = 0;
  for (std::size_t t = 0; t < si.store.tables.size(); ++t) {
    const Table& x = si.store.tables[t];
    const Table& y = field.store.tables[t];
    REQUIRE(x.name == y.name);
    REQUIRE(x.columns.size() == y.columns.size());
    for (std::size_t c = 0; c < x.columns.size(); ++c) {
      INFO(x.name << "." << x.columns[c].name);
      CHECK(x.columns[c].unit == y.columns[c].unit);  // in memory: SI, the field units are the writers' view
      REQUIRE(x.columns[c].values.size() == y.columns[c].values.size());
      double scale = 0.0;
      for (const double v : x.columns[c].values)
        if (std::isfinite(v)) scale = std::max(scale, std::fabs(v));
      std::size_t off = 0;
      for (std::size_t r = 0; r < x.columns[c].values.size(); ++r) {
        const double u = x.columns[c].values[r], v = y.columns[c].values[r];
        if (std::isnan(u) && std::isnan(v)) continue;
        off += close(u, v, scale) ? 0 : 1;
      }
      CHECK(off == 0);
      ++columns;
    }
  }
  CHECK(columns > 50);
}

TEST_CASE("field units: check refuses a bare number that has a field unit, and a unit of another quantity",
          "[post][units]") {
  const std::string text = config_text("ch6_hoisting_drag_field_units.toml");
  const auto bare = test::issues_of(test::edit(text, "\"984.251968503937 ft\"      #", "984.251968503937      #"));
  REQUIRE(bare.size() == 1);
  CHECK(bare[0].key == "s_well_top_vertical_length");
  CHECK_THAT(bare[0].message, Contains("ambiguous") && Contains("m or ft") && Contains("\"1000 ft\""));
  CHECK(bare[0].line == 22);
  const auto wrong = test::issues_of(test::edit(text, "\"9 in\"", "\"9 klbf\""));
  REQUIRE(wrong.size() == 1);
  CHECK_THAT(wrong[0].message, Contains("'klbf' is a unit of N, not of m"));
  const auto unknown = test::issues_of(test::edit(text, "\"9 in\"", "\"9 inches\""));
  REQUIRE(unknown.size() == 1);
  CHECK_THAT(unknown[0].message, Contains("unknown unit 'inches'"));
  const auto no_unit = test::issues_of(test::edit(text, "friction = 0.22 ", "friction = \"0.22 ft\" "));
  REQUIRE(no_unit.size() == 1);
  CHECK_THAT(no_unit[0].message, Contains("found the string '0.22 ft'"));
  const auto system = test::issues_of(test::edit(text, "\nunits = \"field\"", "\nunits = \"imperial\""));
  REQUIRE_FALSE(system.empty());
  CHECK_THAT(system[0].message, Contains("imperial"));
  // Under SI a quantity string is read as well ("9 in"), and a bare number is SI as the schema says.
  const std::string si = config_text("ch6_hoisting_drag.toml");
  CHECK(test::issues_of(test::edit(si, "outer_diameter = 0.2286", "outer_diameter = \"9 in\"")).empty());
}

TEST_CASE("field units: the quantity strings become SI values, and the resolved config reruns them", "[post][units]") {
  const std::string text = config_text("ch6_hoisting_drag_field_units.toml");
  test::TempConfig config(text);
  const host::StudyPlan plan = host::load_study(config.path(), test::builtin_registry(), {}, std::nullopt);
  CHECK(plan.units == "field");
  const ParameterSet& p = plan.cases.front().points.front().study.solver.parameters;
  CHECK(p.real("hole_diameter") == Approx(0.31115).epsilon(1e-15));  // 12.25 in exactly
  CHECK(p.real("s_well_build_rate") == Approx(3.0).epsilon(1e-15));  // 3.048 deg/100 ft = 3 deg/30 m
  CHECK(p.real("mud_density") == Approx(1300.0).epsilon(1e-14));
  CHECK(p.real("s_well_hold_length") == Approx(300.0).epsilon(1e-14));
  CHECK(p.tables("string")[0].real("outer_diameter") == Approx(0.2286).epsilon(1e-15));
  CHECK(plan.cases.front().points.front().study.solver.parameters.real("weight_on_bit") ==
        Approx(2.0e5).epsilon(1e-14));
  // The resolved config writes SI quantity strings under units = "field", so it loads again, to the same bits.
  CHECK_THAT(plan.resolved_toml, Contains("hole_diameter = '0.31114999999999998 m'") ||
                                     Contains("hole_diameter = \"0.31114999999999998 m\""));
  test::TempConfig again(plan.resolved_toml);
  const host::StudyPlan rerun = host::load_study(again.path(), test::builtin_registry(), {}, std::nullopt);
  const ParameterSet& q = rerun.cases.front().points.front().study.solver.parameters;
  for (const char* name : {"hole_diameter", "s_well_build_rate", "mud_density", "s_well_hold_length", "element_length"})
    CHECK(q.real(name) == p.real(name));
  CHECK(q.tables("string")[1].real("inner_diameter") == p.tables("string")[1].real("inner_diameter"));
}

TEST_CASE("field units: a published run writes CSVs in field units and summary.json's display block", "[post][units]") {
  const std::string text = test::edit(config_text("ch6_hoisting_drag_field_units.toml"), "[post.moments]",
                                      "[output]\nwriters = [\"csv\"]\n\n[post.moments]");
  test::TempConfig config(text);
  const host::StudyPlan plan =
      host::load_study(config.path(), test::builtin_registry(), {{"solver.samples", "200"}}, std::nullopt);
  host::RunOptions options;
  options.threads = 1;
  options.quiet = true;
  options.output = config.dir() / "results";
  const host::RunOutcome outcome = host::run_study(plan, test::builtin_registry(), options);
  // The hoisting profile: MD in ft, tension in klbf, the surface row equal to the SI summary over 1 klbf.
  const std::string csv = read_text(outcome.directory / "deterministic" / "hoisting_profile.csv");
  CHECK_THAT(csv.substr(0, csv.find('\n')), Contains("measured_depth [ft]"));
  CHECK_THAT(csv.substr(0, csv.find('\n')), Contains("[klbf]"));
  CHECK_THAT(csv.substr(0, csv.find('\n')), !Contains("[lbf]"));
  const std::string summary = read_text(outcome.directory / "summary.json");
  CHECK_THAT(summary, Contains("\"display\"") && Contains("\"system\": \"field\"") &&
                          Contains("\"hookload_surface_klbf\"") && Contains("\"hookload_surface_N\""));
  // The display value is the SI value over the NIST factor of the klbf (4448.2216152605 N).
  const std::smatch si_match = [&] {
    std::smatch m;
    std::regex_search(summary, m, std::regex(R"("hookload_surface_N": ([-0-9.eE+]+))"));
    return m;
  }();
  std::smatch field_match;
  REQUIRE(si_match.size() == 2);
  REQUIRE(std::regex_search(summary, field_match, std::regex(R"("hookload_surface_klbf": ([-0-9.eE+]+))")));
  CHECK(std::stod(field_match[1]) == Approx(std::stod(si_match[1]) / 4448.2216152605).epsilon(1e-13));
  // A hook load reads in hundreds of klbf, as on a rig floor (the S-well's pick-up: about 276 klbf).
  CHECK(std::stod(field_match[1]) > 100.0);
  CHECK(std::stod(field_match[1]) < 1000.0);
  // The trajectory table it wrote reads back as a survey through its header units ("measured_depth [ft]").
  const std::string trajectory = read_text(outcome.directory / "deterministic" / "trajectory.csv");
  CHECK_THAT(trajectory.substr(0, trajectory.find('\n')), Contains("measured_depth [ft]"));
  const auto stations = well::read_survey_csv((outcome.directory / "deterministic" / "trajectory.csv").string());
  CHECK(stations.back().measured_depth == Approx(1700.0).epsilon(1e-12));
}

TEST_CASE("field units: display labels, densities and summary keys", "[post][units]") {
  CHECK(host::display_label("measured depth (m)", "field") == "measured depth (ft)");
  CHECK(host::display_label("effective tension (kN), compression < 0", "field") ==
        "effective tension (klbf), compression < 0");
  CHECK(host::display_label("torque (kN m)", "field") == "torque (kft lbf)");
  CHECK(host::display_label("friction (1)", "field") == "friction (1)");
  CHECK(host::display_label("measured depth (m)", "si") == "measured depth (m)");
  CHECK(host::display_unit_of("N", "field") == "klbf");
  CHECK(host::display_unit_of("N m", "field") == "kft lbf");
  CHECK(host::display_unit_of("kN", "field") == "klbf");
  CHECK(host::display_unit_of("N/m", "field") == "lbf/ft");  // a force per length stays per foot
  CHECK(host::display_label("hook load (N)", "field") == "hook load (klbf)");
  CHECK(host::display_unit_of("1/N", "field") == "1/klbf");
  CHECK(host::display_unit_of("1/(N m)", "field") == "1/(kft lbf)");
  CHECK(host::display_unit_of("rad/s", "field") == "rpm");
  double factor = 0.0;
  CHECK(host::display_key("hookload_surface_N", "field", factor) == "hookload_surface_klbf");
  CHECK(factor == Approx(4448.2216152605).epsilon(1e-15));
  CHECK(host::display_key("torque_rotating_surface_Nm", "field", factor) == "torque_rotating_surface_kftlbf");
  CHECK(factor == Approx(1355.8179483314004).epsilon(1e-15));
  CHECK(host::display_key("max_compression_kN", "field", factor) == "max_compression_klbf");
  CHECK(factor == Approx(4.4482216152605).epsilon(1e-15));
  CHECK(host::display_key("sinusoidal_length_m", "field", factor) == "sinusoidal_length_ft");
  CHECK(factor == 0.3048);
  CHECK(host::display_key("curvature_per_m", "field", factor).empty());
  CHECK(host::display_key("stick_fraction", "field", factor).empty());
  // A density over N becomes a density over klbf: its integral over the display axis stays 1.
  ResultStore store;
  store.tables.push_back({"h", "", {{"x", "N", {0.0, 4448.2216152605}}, {"density", "1/N", {1.0, 2.0}}}});
  const ResultStore shown = host::to_display_units(store, "field");
  CHECK(shown.tables[0].columns[0].unit == "klbf");
  CHECK(shown.tables[0].columns[0].values[1] == Approx(1.0).epsilon(1e-15));
  CHECK(shown.tables[0].columns[1].unit == "1/klbf");
  CHECK(shown.tables[0].columns[1].values[1] == Approx(2.0 * 4448.2216152605).epsilon(1e-15));
}

TEST_CASE("surveys: units in the header or in a units row, through the unit table", "[post][units]") {
  test::TempConfig folder("", "unused.toml");
  const auto write = [&](const std::string& text) {
    const std::string path = (folder.dir() / "survey.csv").string();
    std::ofstream(path) << text;
    return path;
  };
  auto stations = well::read_survey_csv(write("md [ft],inc [deg],azi [deg]\n0,0,0\n1000,30,45\n"));
  CHECK(stations.back().measured_depth == Approx(304.8).epsilon(1e-15));
  CHECK(stations.back().inclination == Approx(30.0 * M_PI / 180.0).epsilon(1e-15));
  stations = well::read_survey_csv(write("md,inc,azi\nft,deg,deg\n0,0,0\n1000,30,45\n"));
  CHECK(stations.back().measured_depth == Approx(304.8).epsilon(1e-15));
  stations = well::read_survey_csv(write("md,inc,azi\n[m],[rad],[deg]\n0,0,0\n100,0.5,45\n"));
  CHECK(stations.back().inclination == Approx(0.5).epsilon(1e-15));
  stations = well::read_survey_csv(write("md,inc,azi\n0,0,0\n100,30,45\n"));  // no units: m, deg
  CHECK(stations.back().measured_depth == 100.0);
  CHECK_THROWS_WITH(well::read_survey_csv(write("md [klbf],inc,azi\n0,0,0\n100,30,45\n")),
                    Contains("survey.csv:1") && Contains("'klbf' is a unit of N, not of m"));
  CHECK_THROWS_WITH(well::read_survey_csv(write("md,inc,azi\nfoo,bar,baz\n0,0,0\n")), Contains("unknown unit 'foo'"));
  CHECK_THROWS_WITH(well::read_survey_csv(write("md [ft],inc,azi\nft,deg,deg\n0,0,0\n")),
                    Contains("survey.csv:2") && Contains("another row before the data"));
}
