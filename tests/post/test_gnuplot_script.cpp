// The Plot -> gnuplot script translation (plugins/post/gnuplot/gnuplot_script.cpp), without running gnuplot.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "plugins/post/gnuplot/gnuplot_script.hpp"

namespace fs = std::filesystem;
using drillsim::post::GnuplotOutput;
using drillsim::post::GnuplotScriptOptions;
using drillsim::post::make_gnuplot_script;

namespace {

struct Scratch {
  Scratch() {
    std::string pattern = (fs::temp_directory_path() / "drillsim-gpscript-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  fs::path path;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("gnuplot script: every series style, the band behind, verbatim text", "[post][gnuplot]") {
  Scratch scratch;
  drillsim::ResultStore store;
  store.tables.push_back({"t",
                          "",
                          {{"x", "m", {0.0, 1.0, 2.0}},
                           {"lo", "N", {1.0, 2.0, 3.0}},
                           {"hi", "N", {2.0, 3.0, 4.0}},
                           {"y", "N", {0.1, std::nan(""), 1.0 / 3.0}}}});
  drillsim::Plot plot;
  plot.name = "all_styles";
  plot.title = "weight_on_bit \"quoted\"";
  plot.x_label = "measured depth (m)";
  plot.y_label = "force (N)";
  using S = drillsim::SeriesStyle;
  plot.series = {{"t", "x", "y", "", "line", S::line},
                 {"t", "x", "y", "", "points", S::points},
                 {"t", "x", "y", "", "steps", S::steps},
                 {"t", "x", "y", "", "boxes", S::boxes},
                 {"t", "x", "lo", "hi", "band", S::band}};
  plot.notes = {"a", "b"};
  plot.log_y = true;
  GnuplotScriptOptions options;
  options.work_folder = scratch.path;
  options.file_stem = "p";
  std::string script, skipped;
  const drillsim::Status status =
      make_gnuplot_script(plot, store, {{"pngcairo", "out.png"}, {"svg", "out.svg"}}, options, script, skipped);
  REQUIRE(status.is_ok());
  CHECK(skipped.empty());
  CHECK_THAT(script, Catch::Contains("set title \"weight_on_bit \\\"quoted\\\"\""));
  CHECK_THAT(script, Catch::Contains("set xlabel \"measured depth (m)\""));
  CHECK_THAT(script, Catch::Contains("noenhanced"));  // '_' stays an underscore
  CHECK_THAT(script, Catch::Contains("set logscale y"));
  CHECK_THAT(script, Catch::Contains("set label 1 \"a\\nb\""));
  CHECK_THAT(script, Catch::Contains("set terminal pngcairo size 1200,800"));
  CHECK_THAT(script, Catch::Contains("set output \"out.svg\""));
  // The band is drawn first (behind the rest) and fills between y and y_high.
  const std::size_t plot_at = script.find("plot \"");
  REQUIRE(plot_at != std::string::npos);
  CHECK(script.find("p_series4.dat\" using 1:2:3 with filledcurves", plot_at) < script.find("with boxes", plot_at));
  CHECK(script.find("with boxes", plot_at) < script.find("with lines", plot_at));
  CHECK_THAT(script, Catch::Contains("with points") && Catch::Contains("with steps"));
  // Data files, not inline data: every digit kept, NaN for gaps.
  CHECK(slurp(scratch.path / "p_series0.dat") == "0 0.10000000000000001\n1 NaN\n2 0.33333333333333331\n");
  CHECK(slurp(scratch.path / "p_series4.dat") == "0 1 2\n1 2 3\n2 3 4\n");
}

TEST_CASE("gnuplot script: density maps as an image or as cells", "[post][gnuplot]") {
  Scratch scratch;
  drillsim::ResultStore store;
  store.arrays.push_back({"map", "1/(m m)", "", {2, 3}, {"y", "x"}, {1, 2, 3, 4, 5, 6}, {}});
  store.arrays.push_back({"x", "m", "", {3}, {"x"}, {0.0, 1.0, 2.0}, {}});
  store.arrays.push_back({"y", "m", "", {2}, {"y"}, {10.0, 20.0}, {}});
  store.arrays.push_back({"x_log", "m", "", {3}, {"x"}, {1.0, 10.0, 100.0}, {}});
  drillsim::Plot plot;
  plot.name = "map";
  plot.map_array = "map";
  plot.x_array = "x";
  plot.y_array = "y";
  plot.colour_label = "density (1/(m m))";
  GnuplotScriptOptions options;
  options.work_folder = scratch.path;
  options.file_stem = "m";
  std::string script, skipped;
  REQUIRE(make_gnuplot_script(plot, store, {{"svg", "m.svg"}}, options, script, skipped).is_ok());
  CHECK_THAT(script, Catch::Contains("using 1:2:3 with image"));
  CHECK_THAT(script, Catch::Contains("set xrange [-0.5:2.5]") && Catch::Contains("set yrange [5:25]"));
  CHECK_THAT(script, Catch::Contains("set cblabel \"density (1/(m m))\""));
  // Colour-bar ticks at least 8 characters wide, which is what gnuplot places the rotated label by: with '%.10g'
  // the label of a sweep map ran across its 5-digit ticks.
  CHECK_THAT(script, Catch::Contains("set format cb '%8.10g'"));
  // Row-major {ny, nx}: one scan line per y, blank line between.
  CHECK(slurp(scratch.path / "m_map.dat") == "0 10 1\n1 10 2\n2 10 3\n\n0 20 4\n1 20 5\n2 20 6\n\n");

  plot.x_array = "x_log";  // non-uniform: one filled box per cell, edges at the midpoints
  REQUIRE(make_gnuplot_script(plot, store, {{"svg", "m.svg"}}, options, script, skipped).is_ok());
  CHECK_THAT(script, Catch::Contains("using 1:2:3:4:5 with boxxyerror"));
  CHECK_THAT(slurp(scratch.path / "m_map.dat"), Catch::StartsWith("1 10 4.5 5 1\n10 10 24.75 5 2\n100 10 45 5 3\n"));

  plot.y_array = "x";  // 3 coordinates for 2 rows
  const drillsim::Status mismatch = make_gnuplot_script(plot, store, {{"svg", "m.svg"}}, options, script, skipped);
  CHECK_THAT(mismatch.message(), Catch::Contains("'map'") && Catch::Contains("{ny, nx} = {3, 3}"));
}

TEST_CASE("gnuplot script: a plot without finite data is skipped with a reason", "[post][gnuplot]") {
  Scratch scratch;
  drillsim::ResultStore store;
  store.tables.push_back({"t", "", {{"x", "m", {std::nan("")}}, {"y", "N", {1.0}}}});
  drillsim::Plot plot;
  plot.name = "empty";
  plot.series = {{"t", "x", "y", "", "", drillsim::SeriesStyle::line}};
  GnuplotScriptOptions options;
  options.work_folder = scratch.path;
  options.file_stem = "e";
  std::string script, skipped;
  REQUIRE(make_gnuplot_script(plot, store, {{"svg", "e.svg"}}, options, script, skipped).is_ok());
  CHECK(script.empty());
  CHECK_THAT(skipped, Catch::Contains("'empty'") && Catch::Contains("no finite data"));
}
