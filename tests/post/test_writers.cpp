// The writer post-processors (csv, hdf5, gnuplot): round trips through the files they write.
#include <H5Cpp.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <drillsim/sdk.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "post/memory_sink.hpp"
#include "post/sampling.hpp"
#include "support/plugin_fixture.hpp"

namespace fs = std::filesystem;
using drillsim::PostProcessor;
using drillsim::test::make_plugin;

namespace {

/// A fresh folder under the system temporary directory, removed with its content at scope exit.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "drillsim-post-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Sets an environment variable for one scope and restores the previous value (or its absence).
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) previous_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    if (previous_)
      ::setenv(name_, previous_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  const char* name_;
  std::optional<std::string> previous_;
};

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, separator)) fields.push_back(field);
  return fields;
}

std::size_t files_under(const fs::path& folder) {
  std::size_t count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) count += entry.is_regular_file() ? 1 : 0;
  return count;
}

bool gnuplot_on_path() {
  const char* path = std::getenv("PATH");
  for (const std::string& folder : split(path ? path : "", ':')) {
    if (!folder.empty() && ::access((fs::path(folder) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

/// A store like a hoisting-drag study leaves it: a profile with a grey band of all samples and the mean,
/// a histogram of the surface value, and a 2-D density map (the last two made by the analysis plugins).
drillsim::ResultStore plotting_store() {
  drillsim::test::MemorySink sink;
  std::vector<double> depth, low, high, mean;
  for (int i = 0; i <= 100; ++i) {
    const double md = 17.0 * i;
    depth.push_back(md);
    mean.push_back(2.0e5 - 90.0 * md);
    low.push_back(mean.back() - 8.0e3 * (1.0 - md / 1700.0));
    high.push_back(mean.back() + 8.0e3 * (1.0 - md / 1700.0));
  }
  sink.table(
      {"drag/profile",
       "hoisting drag along the string",
       {{"measured_depth", "m", depth}, {"drag_p5", "N", low}, {"drag_p95", "N", high}, {"drag_mean", "N", mean}}});
  drillsim::Plot profile;
  profile.name = "drag_profile";
  profile.title = "Hoisting drag, all Monte Carlo samples";
  profile.x_label = "measured depth (m)";
  profile.y_label = "hoisting drag (N)";
  profile.series = {
      {"drag/profile", "measured_depth", "drag_p5", "drag_p95", "P5-P95 of all samples", drillsim::SeriesStyle::band},
      {"drag/profile", "measured_depth", "drag_mean", "", "mean", drillsim::SeriesStyle::line}};
  profile.notes = {"1000 samples", "friction ~ N(0.22, 0.02)"};
  sink.plot(profile);

  std::vector<double> load = drillsim::test::normal_samples(5000, 21);
  for (double& v : load) v = 2.0e5 + 4.0e3 * v;
  std::vector<double> speed = drillsim::test::normal_samples(5000, 22);
  for (std::size_t i = 0; i < speed.size(); ++i) speed[i] = 10.0 + 0.5 * speed[i] + 1e-4 * (load[i] - 2.0e5);
  const std::vector<drillsim::SampleSet> sets = {{"hookload_surface_N", "N", "surface hook load", load},
                                                 {"bit_speed_rad_per_s", "rad/s", "bit speed", speed}};
  REQUIRE(make_plugin<PostProcessor>("histogram")->analyse({sets[0]}, sink).is_ok());
  REQUIRE(make_plugin<PostProcessor>(
              "histogram_2d", {{"x", std::string("hookload_surface_N")}, {"y", std::string("bit_speed_rad_per_s")}})
              ->analyse(sets, sink)
              .is_ok());
  return std::move(sink.store);
}

}  // namespace

TEST_CASE("csv writer round trip keeps every double exactly", "[post][csv]") {
  ScratchFolder scratch;
  drillsim::ResultStore store;
  const std::vector<double> tricky = {0.1, 1.0 / 3.0, -2.5e300, 4.9e-324, 3.141592653589793, -0.0, 123456789.0};
  std::vector<double> index(tricky.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<double>(i);
  store.tables.push_back({"summary_values", "tricky numbers", {{"index", "1", index}, {"value", "N m", tricky}}});
  store.tables.push_back({"mc/hookload", "", {{"hook_load", "N", {1.5e5, 1.6e5}}}});

  auto writer = make_plugin<PostProcessor>("csv");
  drillsim::WriteReport report;
  const drillsim::Status status = writer->write(store, scratch.path().string(), report);
  REQUIRE(status.is_ok());
  CHECK(report.files == std::vector<std::string>{"summary_values.csv", "mc/hookload.csv"});
  CHECK(report.warnings.empty());

  std::ifstream in(scratch.path() / "summary_values.csv");
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(line == "index [1],value [N m]");  // ONE header line: "name [unit]"
  std::size_t row = 0;
  while (std::getline(in, line)) {
    const auto fields = split(line, ',');
    REQUIRE(fields.size() == 2);
    REQUIRE(row < tricky.size());
    CHECK(std::strtod(fields[0].c_str(), nullptr) == index[row]);
    const double back = std::strtod(fields[1].c_str(), nullptr);
    CHECK(back == tricky[row]);
    CHECK(std::signbit(back) == std::signbit(tricky[row]));
    ++row;
  }
  CHECK(row == tricky.size());
  CHECK(read_file(scratch.path() / "mc" / "hookload.csv") == "hook_load [N]\n150000\n160000\n");
  CHECK(files_under(scratch.path()) == 2);  // no temporary files left behind
}

TEST_CASE("csv writer reports a failed write naming the file", "[post][csv]") {
  ScratchFolder scratch;
  std::ofstream(scratch.path() / "blocker") << "a file where a folder is needed";
  drillsim::ResultStore store;
  store.tables.push_back({"blocker/table", "", {{"x", "m", {1.0}}}});
  drillsim::WriteReport report;
  const drillsim::Status status = make_plugin<PostProcessor>("csv")->write(store, scratch.path().string(), report);
  CHECK_FALSE(status.is_ok());
  CHECK_THAT(status.message(), Catch::Contains("blocker"));
  CHECK(report.files.empty());

  drillsim::ResultStore unsafe;
  unsafe.tables.push_back({"../escape", "", {{"x", "m", {1.0}}}});
  const drillsim::Status escape = make_plugin<PostProcessor>("csv")->write(unsafe, scratch.path().string(), report);
  CHECK_THAT(escape.message(), Catch::Contains("'../escape'"));

  drillsim::ResultStore ragged;
  ragged.tables.push_back({"ragged", "", {{"x", "m", {1.0, 2.0}}, {"y", "m", {1.0}}}});
  const drillsim::Status rows = make_plugin<PostProcessor>("csv")->write(ragged, scratch.path().string(), report);
  CHECK_THAT(rows.message(), Catch::Contains("'ragged'") && Catch::Contains("'y' has 1 rows"));
}

TEST_CASE("hdf5 writer round trip with unit, doc, dimension names and attributes", "[post][hdf5]") {
  ScratchFolder scratch;
  drillsim::ResultStore store;
  store.arrays.push_back({"density/slip",
                          "1/(rad rad/s)",
                          "joint density in slip",
                          {2, 3},
                          {"bit_speed", "bit_angle"},
                          {0.1, 1.0 / 3.0, 2.0, -4.9e-324, 5e300, 6.0},
                          {{"samples", "10000"}, {"seed", "42"}}});
  store.arrays.push_back({"profile_depth", "m", "measured depth", {4}, {}, {0.0, 30.0, 60.0, 90.0}, {}});

  drillsim::WriteReport report;
  const drillsim::Status status = make_plugin<PostProcessor>("hdf5")->write(store, scratch.path().string(), report);
  REQUIRE(status.is_ok());
  CHECK(report.files == std::vector<std::string>{"results.h5"});
  CHECK(files_under(scratch.path()) == 1);

  H5::H5File file((scratch.path() / "results.h5").string(), H5F_ACC_RDONLY);
  const H5::DataSet slip = file.openDataSet("density/slip");
  const H5::DataSpace space = slip.getSpace();
  REQUIRE(space.getSimpleExtentNdims() == 2);
  hsize_t dims[2];
  space.getSimpleExtentDims(dims);
  CHECK(dims[0] == 2);
  CHECK(dims[1] == 3);
  std::vector<double> data(6);
  slip.read(data.data(), H5::PredType::NATIVE_DOUBLE);
  CHECK(data == store.arrays[0].data);  // bit-exact

  auto string_attribute = [](const H5::DataSet& dataset, const char* name) {
    const H5::Attribute attribute = dataset.openAttribute(name);
    std::string value;
    attribute.read(attribute.getStrType(), value);
    return value;
  };
  CHECK(string_attribute(slip, "unit") == "1/(rad rad/s)");
  CHECK(string_attribute(slip, "doc") == "joint density in slip");
  CHECK(string_attribute(slip, "samples") == "10000");
  CHECK(string_attribute(slip, "seed") == "42");

  const H5::Attribute names = slip.openAttribute("dimension_names");
  const H5::DataSpace names_space = names.getSpace();
  hsize_t count = 0;
  names_space.getSimpleExtentDims(&count);
  REQUIRE(count == 2);
  std::vector<char*> raw(2, nullptr);
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  names.read(type, raw.data());
  CHECK(std::string(raw[0]) == "bit_speed");
  CHECK(std::string(raw[1]) == "bit_angle");
  H5Dvlen_reclaim(type.getId(), names_space.getId(), H5P_DEFAULT, raw.data());

  const H5::DataSet depth = file.openDataSet("profile_depth");
  CHECK(string_attribute(depth, "unit") == "m");
  CHECK_FALSE(depth.attrExists("dimension_names"));
  std::vector<double> md(4);
  depth.read(md.data(), H5::PredType::NATIVE_DOUBLE);
  CHECK(md == std::vector<double>{0.0, 30.0, 60.0, 90.0});
}

TEST_CASE("hdf5 writer reports failures naming the file or the array", "[post][hdf5]") {
  ScratchFolder scratch;
  drillsim::ResultStore store;
  store.arrays.push_back({"a", "m", "", {2, 2}, {}, {1.0, 2.0, 3.0}, {}});
  drillsim::WriteReport report;
  auto writer = make_plugin<PostProcessor>("hdf5");
  const drillsim::Status shape = writer->write(store, scratch.path().string(), report);
  CHECK_THAT(shape.message(), Catch::Contains("'a'") && Catch::Contains("shape {2, 2}"));

  store.arrays = {{"a", "m", "", {1}, {}, {1.0}, {}}, {"a/b", "m", "", {1}, {}, {2.0}, {}}};  // "a" is no group
  const drillsim::Status clash = writer->write(store, scratch.path().string(), report);
  CHECK_FALSE(clash.is_ok());
  CHECK_THAT(clash.message(), Catch::Contains("results.h5") && Catch::Contains("'a/b'"));
  CHECK(files_under(scratch.path()) == 0);  // neither results.h5 nor its temporary

  std::ofstream(scratch.path() / "blocker") << "a file where a folder is needed";
  store.arrays = {{"a", "m", "", {1}, {}, {1.0}, {}}};
  const drillsim::Status folder = writer->write(store, (scratch.path() / "blocker" / "run").string(), report);
  CHECK_FALSE(folder.is_ok());
  CHECK_THAT(folder.message(), Catch::Contains("blocker"));
  CHECK(report.files.empty());
}

TEST_CASE("gnuplot writer renders a band+line profile, a boxes histogram and a density map", "[post][gnuplot]") {
  // gnuplot-nox is a dependency of the suite (.ci/setup): its absence is a failure, not a silent pass.
  REQUIRE(gnuplot_on_path());
  ScratchFolder scratch;
  const drillsim::ResultStore store = plotting_store();
  REQUIRE(store.plots.size() == 3);
  drillsim::WriteReport report;
  const drillsim::Status status = make_plugin<PostProcessor>("gnuplot")->write(store, scratch.path().string(), report);
  REQUIRE(status.is_ok());
  INFO("warnings: " << (report.warnings.empty() ? std::string("none") : report.warnings.front()));
  CHECK(report.warnings.empty());
  const std::vector<std::string> stems = {"drag_profile", "hookload_surface_N_density",
                                          "bit_speed_rad_per_s_vs_hookload_surface_N_density"};
  REQUIRE(report.files.size() == 6);
  for (const std::string& stem : stems) {
    const std::string png = read_file(scratch.path() / "plots" / (stem + ".png"));
    const std::string svg = read_file(scratch.path() / "plots" / (stem + ".svg"));
    INFO(stem);
    CHECK(png.size() > 5000);
    CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    CHECK(svg.size() > 1000);
    CHECK(svg.find("<svg") != std::string::npos);
    CHECK(svg.find("</svg>") != std::string::npos);
  }
  CHECK(read_file(scratch.path() / "plots" / "drag_profile.svg").find("hoisting drag (N)") != std::string::npos);
  CHECK(files_under(scratch.path()) == 6);  // no temporary images left behind

  if (const char* keep = std::getenv("DRILLSIM_KEEP_PLOTS")) {  // for looking at the images by hand
    fs::copy(scratch.path() / "plots", keep, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
}

TEST_CASE("gnuplot writer without gnuplot on PATH warns once and writes nothing", "[post][gnuplot]") {
  ScratchFolder scratch;
  const fs::path empty_bin = scratch.path() / "empty_bin";
  const fs::path results = scratch.path() / "results";
  fs::create_directories(empty_bin);
  fs::create_directories(results);
  const drillsim::ResultStore store = plotting_store();
  drillsim::WriteReport report;
  auto writer = make_plugin<PostProcessor>("gnuplot");
  {
    ScopedEnvironment path("PATH", empty_bin.string());
    REQUIRE(writer->write(store, results.string(), report).is_ok());
  }
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0] == "gnuplot not found on PATH: 3 plots skipped (data is in the CSV/HDF5 files)");
  CHECK(report.files.empty());
  CHECK(files_under(results) == 0);
}

/// A stand-in gnuplot for the writer's batches (`print "marker"`, `reset session`, `load "plot.gp"` per plot): it
/// answers the terminal probe, prints each marker, fails on a plot script containing BROKEN, prints a warning for
/// one containing WARNME, and writes a small file to every `set output` of the others.
constexpr const char* fake_gnuplot_script =
    "#!/bin/sh\n"
    "[ \"$1\" = -e ] && exit 0\n"
    "while read -r command argument; do\n"
    "  argument=${argument#\\\"}; argument=${argument%\\\"}\n"
    "  case $command in\n"
    "    print) echo \"$argument\" >&2 ;;\n"
    "    load)\n"
    "      if grep -q BROKEN \"$argument\"; then echo 'fake gnuplot: cannot draw' >&2; exit 1; fi\n"
    "      if grep -q WARNME \"$argument\"; then echo 'fake gnuplot: warning: odd range' >&2; fi\n"
    "      sed -n 's/^set output \"\\(.*\\)\"$/\\1/p' \"$argument\" | while read -r f; do echo image > \"$f\"; done "
    ";;\n"
    "  esac\n"
    "done < \"$1\"\n";

/// Writes plotting_store() (three plots, the second titled `second_title`) into <folder>/results with the fake
/// gnuplot above first on PATH.
drillsim::Status write_with_fake_gnuplot(const fs::path& folder, const std::string& second_title,
                                         drillsim::ResultStore& store, drillsim::WriteReport& report) {
  const fs::path bin = folder / "bin";
  fs::create_directories(bin);
  fs::create_directories(folder / "results");
  {
    std::ofstream fake(bin / "gnuplot");
    fake << fake_gnuplot_script;
  }
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  REQUIRE(store.plots.size() == 3);
  store.plots[1].title = second_title;
  ScopedEnvironment path("PATH", bin.string() + ":/usr/bin:/bin");
  return make_plugin<PostProcessor>("gnuplot")->write(store, (folder / "results").string(), report);
}

TEST_CASE("gnuplot writer: a plot that gnuplot fails on is named, earlier ones kept, none half-written",
          "[post][gnuplot]") {
  // A stand-in gnuplot: answers the terminal probe, fails on the script of the plot titled BROKEN, and writes a
  // small file to every `set output` of the others. The plots are rendered several at a time, so the third one
  // has its images (under temporary names) by the time the second is found to have failed.
  ScratchFolder scratch;
  const fs::path results = scratch.path() / "results";
  drillsim::ResultStore store = plotting_store();
  drillsim::WriteReport report;
  const drillsim::Status status = write_with_fake_gnuplot(scratch.path(), "BROKEN", store, report);
  CHECK_FALSE(status.is_ok());
  CHECK_THAT(status.message(), Catch::Contains("rendering plot '" + store.plots[1].name + "'") &&
                                   Catch::Contains("fake gnuplot: cannot draw"));
  // As a one-at-a-time loop: the first plot's two images are committed, nothing of the third is left.
  CHECK(report.files ==
        std::vector<std::string>{"plots/" + store.plots[0].name + ".png", "plots/" + store.plots[0].name + ".svg"});
  CHECK(files_under(results) == 2);
}

TEST_CASE("gnuplot writer: a warning printed while drawing one plot of a batch is reported for that plot only",
          "[post][gnuplot]") {
  ScratchFolder scratch;
  const fs::path results = scratch.path() / "results";
  drillsim::ResultStore store = plotting_store();
  drillsim::WriteReport report;
  const drillsim::Status status = write_with_fake_gnuplot(scratch.path(), "WARNME", store, report);
  REQUIRE(status.is_ok());
  CHECK(report.files.size() == 6);
  CHECK(report.warnings ==
        std::vector<std::string>{"gnuplot: plot '" + store.plots[1].name + "': fake gnuplot: warning: odd range"});
}

TEST_CASE("gnuplot writer rejects unknown formats and plots that read missing data", "[post][gnuplot]") {
  CHECK_THROWS_WITH(make_plugin<PostProcessor>("gnuplot", {{"formats", std::vector<std::string>{"png", "jpeg"}}}),
                    Catch::Contains("'formats'") && Catch::Contains("'jpeg'"));
  REQUIRE(gnuplot_on_path());
  ScratchFolder scratch;
  drillsim::ResultStore store;
  drillsim::Plot plot;
  plot.name = "broken";
  plot.series = {{"no_such_table", "x", "y", "", "curve", drillsim::SeriesStyle::line}};
  store.plots.push_back(plot);
  drillsim::WriteReport report;
  const drillsim::Status status = make_plugin<PostProcessor>("gnuplot")->write(store, scratch.path().string(), report);
  CHECK_THAT(status.message(), Catch::Contains("'broken'") && Catch::Contains("'no_such_table'"));
}
