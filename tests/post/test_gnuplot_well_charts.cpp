// Well charts in the gnuplot script (issue 17, item 1): depth drawn downward, shaded intervals apart.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "plugins/post/gnuplot/gnuplot_script.hpp"

namespace fs = std::filesystem;
using drillsim::post::GnuplotScriptOptions;
using drillsim::post::make_gnuplot_script;
using S = drillsim::SeriesStyle;

namespace {

struct WellChartScratch {
  WellChartScratch() {
    std::string pattern = (fs::temp_directory_path() / "drillsim-wellchart-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~WellChartScratch() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  fs::path path;
};

std::string script_of(const drillsim::Plot& plot, const drillsim::ResultStore& store, const fs::path& folder) {
  GnuplotScriptOptions options;
  options.work_folder = folder;
  options.file_stem = "w";
  std::string script, skipped;
  REQUIRE(make_gnuplot_script(plot, store, {{"svg", "w.svg"}}, options, script, skipped).is_ok());
  REQUIRE(skipped.empty());
  return script;
}

drillsim::ResultStore chart_store() {
  drillsim::ResultStore store;
  store.tables.push_back({"chart",
                          "",
                          {{"measured_depth", "m", {0.0, 100.0}},
                           {"tension_hoisting", "kN", {50.0, 0.0}},
                           {"tension_lowering", "kN", {30.0, -10.0}}}});
  store.tables.push_back({"shade",
                          "",
                          {{"span", "kN", {-10.0, 50.0}},
                           {"top_0", "m", {60.0, 60.0}},
                           {"bottom_0", "m", {80.0, 80.0}},
                           {"top_1", "m", {90.0, 90.0}},
                           {"bottom_1", "m", {95.0, 95.0}}}});
  return store;
}

}  // namespace

TEST_CASE("gnuplot script: a depth on the y axis runs downward, the key moves out of the curves' way",
          "[post][gnuplot]") {
  WellChartScratch scratch;
  const drillsim::ResultStore store = chart_store();
  drillsim::Plot plot;
  plot.name = "chart";
  plot.series = {{"shade", "span", "top_0", "bottom_0", "slack-off: sinusoidally buckled", S::band},
                 {"chart", "tension_hoisting", "measured_depth", "", "pick-up", S::line},
                 {"chart", "tension_lowering", "measured_depth", "", "slack-off", S::line}};
  plot.notes = {"a note"};
  const std::string script = script_of(plot, store, scratch.path);
  CHECK_THAT(script, Catch::Contains("set yrange [*:*] reverse"));
  CHECK_THAT(script, Catch::Contains("set key outside right"));
  CHECK_THAT(script, !Catch::Contains("set offsets"));  // the room above the data is for an upward axis

  // Depth along x (the per-operation profiles), or a y that is not a depth: upward as before.
  plot.series = {{"chart", "measured_depth", "tension_hoisting", "", "pick-up", S::line}};
  CHECK_THAT(script_of(plot, store, scratch.path), !Catch::Contains("reverse"));
  // One curve that is not against depth decides: no reversal of a mixed plot.
  plot.series = {{"chart", "tension_hoisting", "measured_depth", "", "pick-up", S::line},
                 {"chart", "measured_depth", "tension_lowering", "", "other", S::line}};
  CHECK_THAT(script_of(plot, store, scratch.path), !Catch::Contains("reverse"));
}

TEST_CASE("gnuplot script: labelled bands get colours of their own, unlabelled ones continue", "[post][gnuplot]") {
  WellChartScratch scratch;
  const drillsim::ResultStore store = chart_store();
  drillsim::Plot plot;
  plot.name = "bands";
  plot.series = {{"shade", "span", "top_0", "bottom_0", "sinusoidal", S::band},
                 {"shade", "span", "top_1", "bottom_1", "", S::band},
                 {"shade", "span", "top_1", "bottom_1", "helical", S::band},
                 {"chart", "tension_hoisting", "measured_depth", "", "pick-up", S::line}};
  const std::string script = script_of(plot, store, scratch.path);
  auto clause = [&](int k) {
    const std::size_t at = script.find("w_series" + std::to_string(k) + ".dat\"");
    REQUIRE(at != std::string::npos);
    return script.substr(at, script.find('\n', at) - at);
  };
  CHECK_THAT(clause(0), Catch::Contains("fc rgb '#c8c8c8' fs solid 1.0"));  // the envelope's grey
  CHECK_THAT(clause(1), Catch::Contains("fc rgb '#c8c8c8' fs solid 1.0"));  // continues the one above
  CHECK_THAT(clause(2), Catch::Contains("fc rgb '#f4a582' fs transparent solid 0.5"));
  CHECK_THAT(clause(1), Catch::Contains("notitle"));
}

TEST_CASE("gnuplot script: a constant axis gets the other axis's width, not gnuplot's empty-range warning",
          "[post][gnuplot]") {
  WellChartScratch scratch;
  drillsim::ResultStore store;
  // The plan view of a well in the north-south plane: east = 0 everywhere, north 0 ... 100 m.
  store.tables.push_back({"t", "", {{"east", "m", {0.0, 0.0, 0.0}}, {"north", "m", {0.0, 40.0, 100.0}}}});
  drillsim::Plot plot;
  plot.name = "plan";
  plot.series = {{"t", "east", "north", "", "well path", S::line}};
  std::string script = script_of(plot, store, scratch.path);
  CHECK_THAT(script, Catch::Contains("set xrange [-50:50]"));
  CHECK_THAT(script, !Catch::Contains("set yrange"));
  // A constant depth axis (one station) runs downward too; a constant value alone gets +-10 % (at least 1).
  store.tables.push_back({"u", "", {{"force", "kN", {5.0, 5.0}}, {"measured_depth", "m", {30.0, 30.0}}}});
  plot.series = {{"u", "force", "measured_depth", "", "", S::line}};
  script = script_of(plot, store, scratch.path);
  CHECK_THAT(script, Catch::Contains("set xrange [4:6]"));
  CHECK_THAT(script, Catch::Contains("set yrange [33:27]"));
}

TEST_CASE("gnuplot script: a line with a third column is a 3-D curve, depth downward at equal scales",
          "[post][gnuplot]") {
  WellChartScratch scratch;
  drillsim::ResultStore store;
  // A well path: vertical to 300 m, then out to the north and turning east; 6 nodes.
  store.tables.push_back({"trajectory",
                          "",
                          {{"east", "m", {0.0, 0.0, 0.0, 20.0, 90.0, 200.0}},
                           {"north", "m", {0.0, 0.0, 40.0, 110.0, 160.0, 170.0}},
                           {"true_vertical_depth", "m", {0.0, 300.0, 520.0, 700.0, 850.0, 950.0}}}});
  drillsim::Plot plot;
  plot.name = "trajectory_3d";
  plot.x_label = "east (m)";
  plot.y_label = "north (m)";
  plot.series = {{"trajectory", "east", "north", "true_vertical_depth", "well path", S::line}};
  std::string script = script_of(plot, store, scratch.path);
  CHECK_THAT(script, Catch::Contains("\nsplot \""));
  CHECK_THAT(script, Catch::Contains(" using 1:2:3 with lines"));
  CHECK_THAT(script, Catch::Contains("set view equal xyz"));
  // A cube of side 950 m (the TVD span) around the path: equal scales that fit the frame.
  CHECK_THAT(script, Catch::Contains("set xrange [-375:575]"));
  CHECK_THAT(script, Catch::Contains("set yrange [-390:560]"));
  // TVD downward: gnuplot does not reverse a 3-D axis, so the data hold -TVD and the tics name the depth.
  CHECK_THAT(script, Catch::Contains("set zrange [-950:0]"));
  CHECK_THAT(script, Catch::Contains("set ztics (\"0\" 0, \"200\" -200, \"400\" -400, \"600\" -600, \"800\" -800)"));
  CHECK_THAT(script, Catch::Contains("set zlabel \"true vertical depth (m), downward\""));
  // The data file: one row per node, three columns.
  std::ifstream data(scratch.path / "w_series0.dat");
  std::string line;
  std::size_t rows = 0;
  const std::vector<double> tvd = {0.0, 300.0, 520.0, 700.0, 850.0, 950.0};
  while (std::getline(data, line))
    if (!line.empty()) {
      std::istringstream fields(line);
      double a = 0, b = 0, c = 0;
      CHECK(static_cast<bool>(fields >> a >> b >> c));
      CHECK(c == -tvd[rows]);
      ++rows;
    }
  CHECK(rows == 6);
  // A well in one vertical plane (east = 0): the constant axis gets the cube's side too, no empty range.
  store.tables.front().columns[0].values.assign(6, 0.0);
  script = script_of(plot, store, scratch.path);
  CHECK_THAT(script, Catch::Contains("set xrange [-475:475]"));
  // A band cannot join a 3-D figure.
  plot.series.push_back({"trajectory", "east", "north", "true_vertical_depth", "band", S::band});
  drillsim::post::GnuplotScriptOptions options;
  options.work_folder = scratch.path;
  options.file_stem = "w";
  std::string text, skipped;
  CHECK_FALSE(make_gnuplot_script(plot, store, {{"svg", "w.svg"}}, options, text, skipped).is_ok());
}

TEST_CASE("gnuplot renders the 3-D well path without a warning", "[post][gnuplot]") {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    WARN("gnuplot is not installed: the 3-D rendering check is skipped");
    return;
  }
  WellChartScratch scratch;
  drillsim::ResultStore store;
  store.tables.push_back({"trajectory",
                          "",
                          {{"east", "m", {0.0, 0.0, 0.0, 0.0}},
                           {"north", "m", {0.0, 0.0, 50.0, 400.0}},
                           {"true_vertical_depth", "m", {0.0, 300.0, 600.0, 900.0}}}});
  drillsim::Plot plot;
  plot.name = "trajectory_3d";
  plot.series = {{"trajectory", "east", "north", "true_vertical_depth", "well path", S::line}};
  drillsim::post::GnuplotScriptOptions options;
  options.work_folder = scratch.path;
  options.file_stem = "w";
  std::string script, skipped;
  const fs::path svg = scratch.path / "w.svg";
  REQUIRE(make_gnuplot_script(plot, store, {{"svg", svg}}, options, script, skipped).is_ok());
  {
    std::ofstream out(scratch.path / "w.gp");
    out << script;
  }
  const std::string command = "gnuplot " + (scratch.path / "w.gp").string() + " 2> " + (scratch.path / "err").string();
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream err(scratch.path / "err");
  const std::string warnings((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  CHECK(warnings.empty());
  CHECK(fs::file_size(svg) > 1000);
}
