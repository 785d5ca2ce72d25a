// Well charts in the gnuplot script (issue 17, item 1): depth drawn downward, shaded intervals apart.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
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
