// The analysis post-processors (moments, percentiles, histogram, histogram_2d) loaded as plugins.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <string>
#include <vector>

#include "post/memory_sink.hpp"
#include "post/sampling.hpp"
#include "support/plugin_fixture.hpp"

using drillsim::PostProcessor;
using drillsim::SampleSet;
using drillsim::test::make_plugin;
using drillsim::test::MemorySink;

namespace {

std::vector<SampleSet> two_sets() {
  std::vector<double> load = drillsim::test::normal_samples(4000, 11);
  for (double& v : load) v = 1.5e5 + 2.0e3 * v;  // a hook load around 150 kN
  std::vector<double> speed = drillsim::test::normal_samples(4000, 12);
  for (double& v : speed) v = 10.0 + 0.5 * v;
  return {{"hookload_surface_N", "N", "surface hook load", load},
          {"bit_speed_rad_per_s", "rad/s", "bit angular speed", speed}};
}

const drillsim::Table* table_named(const drillsim::ResultStore& store, const std::string& name) {
  for (const auto& t : store.tables) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const drillsim::Array* array_named(const drillsim::ResultStore& store, const std::string& name) {
  for (const auto& a : store.arrays) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

}  // namespace

TEST_CASE("moments plugin writes <set>.mean etc. for every set", "[post][moments]") {
  auto plugin = make_plugin<PostProcessor>("moments");
  const auto sets = two_sets();
  MemorySink sink;
  const drillsim::Status status = plugin->analyse(sets, sink);
  REQUIRE(status.is_ok());
  // The definitions of drillsim/statistics.hpp written out here, not through the functions the plugin calls.
  const std::vector<double>& x = sets[0].values;
  const double n = static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += v;
  const double mean = sum / n;
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : x) {
    m2 += (v - mean) * (v - mean) / n;
    m3 += std::pow(v - mean, 3) / n;
    m4 += std::pow(v - mean, 4) / n;
  }
  const double std = std::sqrt(m2 * n / (n - 1.0));
  const double ses = std::sqrt(6.0 * n * (n - 1.0) / ((n - 2.0) * (n + 1.0) * (n + 3.0)));
  CHECK(sink.at("hookload_surface_N.mean") == Approx(mean).epsilon(1e-13));
  CHECK(sink.at("hookload_surface_N.std") == Approx(std).epsilon(1e-9));
  CHECK(sink.at("hookload_surface_N.skewness") == Approx(m3 / std::pow(m2, 1.5)).margin(1e-9));
  CHECK(sink.at("hookload_surface_N.kurtosis") == Approx(m4 / (m2 * m2)).epsilon(1e-9));
  CHECK(sink.at("hookload_surface_N.mean_stderr") == Approx(std / std::sqrt(n)).epsilon(1e-9));
  CHECK(sink.at("hookload_surface_N.std_stderr") == Approx(std::sqrt((m4 - m2 * m2) / (4.0 * m2 * n))).epsilon(1e-9));
  CHECK(sink.at("hookload_surface_N.skewness_stderr") == Approx(ses).epsilon(1e-12));
  CHECK(sink.at("hookload_surface_N.kurtosis_stderr") ==
        Approx(std::sqrt(4.0 * (n * n - 1.0) * ses * ses / ((n - 3.0) * (n + 5.0)))).epsilon(1e-12));
  CHECK(sink.at("hookload_surface_N.samples") == 4000.0);
  CHECK(sink.at("hookload_surface_N.minimum") == *std::min_element(x.begin(), x.end()));
  CHECK(sink.at("hookload_surface_N.maximum") == *std::max_element(x.begin(), x.end()));
  // The data were drawn from N(150 kN, (2 kN)^2): within k = 4 standard errors (mean 32 N, std 22 N), normal
  // skewness 0 and kurtosis 3 within 4 of their normal-theory errors (0.039, 0.077).
  CHECK(std::fabs(mean - 1.5e5) < 4.0 * 2.0e3 / std::sqrt(n));
  CHECK(std::fabs(std - 2.0e3) < 4.0 * 2.0e3 / std::sqrt(2.0 * n));
  CHECK(std::fabs(sink.at("hookload_surface_N.skewness")) < 4.0 * ses);
  CHECK(std::fabs(sink.at("hookload_surface_N.kurtosis") - 3.0) < 4.0 * 2.0 * ses);
  CHECK(sink.has("bit_speed_rad_per_s.mean"));
  CHECK(sink.scalars.size() == 22);
}

TEST_CASE("moments plugin: quantities selects sets and names unknown ones", "[post][moments]") {
  const auto sets = two_sets();
  auto one = make_plugin<PostProcessor>("moments", {{"quantities", std::vector<std::string>{"bit_speed_rad_per_s"}}});
  MemorySink sink;
  REQUIRE(one->analyse(sets, sink).is_ok());
  CHECK(sink.has("bit_speed_rad_per_s.kurtosis"));
  CHECK_FALSE(sink.has("hookload_surface_N.mean"));

  auto wrong = make_plugin<PostProcessor>("moments", {{"quantities", std::vector<std::string>{"torque_Nm"}}});
  MemorySink unused;
  const drillsim::Status status = wrong->analyse(sets, unused);
  CHECK(status.code() == drillsim::StatusCode::invalid_parameter);
  CHECK_THAT(status.message(), Catch::Contains("'torque_Nm'") && Catch::Contains("hookload_surface_N"));

  const std::vector<SampleSet> empty = {{"weight_on_bit_N", "N", "", {}}};
  auto all = make_plugin<PostProcessor>("moments");
  const drillsim::Status no_samples = all->analyse(empty, unused);
  CHECK_FALSE(no_samples.is_ok());
  CHECK_THAT(no_samples.message(), Catch::Contains("weight_on_bit_N"));
}

TEST_CASE("percentiles plugin writes p5/p50/p95 and their standard errors", "[post][percentiles]") {
  const auto sets = two_sets();
  auto plugin =
      make_plugin<PostProcessor>("percentiles", {{"levels", std::vector<double>{0.05, 0.5, 0.975, 1.0}},
                                                 {"quantities", std::vector<std::string>{"hookload_surface_N"}}});
  MemorySink sink;
  REQUIRE(plugin->analyse(sets, sink).is_ok());
  // Order statistics sorted here: the level q sits between x_(floor(q (n - 1))) and the next one (0-based).
  std::vector<double> sorted = sets[0].values;
  std::sort(sorted.begin(), sorted.end());
  const auto between = [&](double value, double q) {
    const double h = q * static_cast<double>(sorted.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(h));
    const double above = sorted[std::min(below + 1, sorted.size() - 1)];
    return value >= sorted[below] && value <= above &&
           value == Approx(sorted[below] + (h - std::floor(h)) * (above - sorted[below])).epsilon(1e-14);
  };
  CHECK(between(sink.at("hookload_surface_N.p5"), 0.05));
  CHECK(between(sink.at("hookload_surface_N.p50"), 0.5));
  CHECK(between(sink.at("hookload_surface_N.p97_5"), 0.975));
  CHECK(sink.at("hookload_surface_N.p100") == sorted.back());
  CHECK_FALSE(sink.has("hookload_surface_N.p100_stderr"));
  // Median of N(150 kN, 2 kN): its asymptotic standard error is sigma sqrt(pi / 2) / sqrt(n) = 40 N; the
  // plugin's kernel-density estimate of it within 10 % (the density estimate's own error at n = 4000 is ~3 %),
  // and the median within k = 4 of it.
  const double median_se = 2.0e3 * std::sqrt(3.14159265358979 / 2.0) / std::sqrt(4000.0);
  CHECK(sink.at("hookload_surface_N.p50_stderr") == Approx(median_se).epsilon(0.1));
  CHECK(std::fabs(sink.at("hookload_surface_N.p50") - 1.5e5) < 4.0 * median_se);
  // p5 of the normal: mean - 1.6449 sigma, with SE sqrt(0.05 * 0.95 / n) / phi(1.6449) = 2.11 sigma / sqrt(n).
  CHECK(std::fabs(sink.at("hookload_surface_N.p5") - (1.5e5 - 1.6449 * 2.0e3)) <
        4.0 * 2.11 * 2.0e3 / std::sqrt(4000.0));

  CHECK_THROWS_WITH(make_plugin<PostProcessor>("percentiles", {{"levels", std::vector<double>{0.5, 1.2}}}),
                    Catch::Contains("levels") && Catch::Contains("1.2"));
}

TEST_CASE("histogram plugin writes a density table and a boxes plot with the moments", "[post][histogram]") {
  const auto sets = two_sets();
  auto plugin = make_plugin<PostProcessor>(
      "histogram", {{"quantities", std::vector<std::string>{"hookload_surface_N"}}, {"bins", std::int64_t{40}}});
  MemorySink sink;
  REQUIRE(plugin->analyse(sets, sink).is_ok());
  const drillsim::Table* table = table_named(sink.store, "hookload_surface_N_density");
  REQUIRE(table != nullptr);
  REQUIRE(table->columns.size() == 5);
  CHECK(table->columns[0].name == "bin_centre");
  CHECK(table->columns[0].unit == "N");
  CHECK(table->columns[1].name == "density");
  CHECK(table->columns[1].unit == "1/N");
  CHECK(table->columns[2].unit == "1/N");
  CHECK(table->columns[4].name == "normal_density");
  CHECK(table->columns[0].values.size() == 40);
  const double width = table->columns[0].values[1] - table->columns[0].values[0];
  double integral = 0.0, normal_integral = 0.0;
  for (std::size_t i = 0; i < 40; ++i) {
    integral += table->columns[1].values[i] * width;
    normal_integral += table->columns[4].values[i] * width;
  }
  CHECK(integral == Approx(1.0).epsilon(1e-9));
  // The fitted normal curve over the sample range (about +/- 3.5 std) holds almost all its mass.
  CHECK(normal_integral == Approx(1.0).epsilon(0.01));

  REQUIRE(sink.store.plots.size() == 1);
  const drillsim::Plot& plot = sink.store.plots[0];
  CHECK(plot.name == "hookload_surface_N_density");
  CHECK(plot.x_label == "surface hook load (N)");
  CHECK(plot.y_label == "probability density (1/N)");
  REQUIRE(plot.series.size() == 2);
  CHECK(plot.series[0].style == drillsim::SeriesStyle::boxes);
  CHECK(plot.series[0].table == table->name);
  REQUIRE(plot.notes.size() >= 5);
  CHECK_THAT(plot.notes[1], Catch::StartsWith("mean = ") && Catch::EndsWith(" N"));
  CHECK_THAT(plot.notes[3], Catch::StartsWith("skewness = "));
  CHECK_THAT(plot.notes[4], Catch::StartsWith("kurtosis = "));

  CHECK_THROWS_WITH(make_plugin<PostProcessor>("histogram", {{"range", std::vector<double>{2.0, 1.0}}}),
                    Catch::Contains("'range'") && Catch::Contains("low < high"));
}

TEST_CASE("histogram_2d plugin writes the joint density array, coordinates and a map plot", "[post][histogram]") {
  const auto sets = two_sets();
  auto plugin = make_plugin<PostProcessor>("histogram_2d", {{"x", std::string("hookload_surface_N")},
                                                            {"y", std::string("bit_speed_rad_per_s")},
                                                            {"bins_x", std::int64_t{16}},
                                                            {"bins_y", std::int64_t{12}}});
  MemorySink sink;
  REQUIRE(plugin->analyse(sets, sink).is_ok());
  const std::string base = "bit_speed_rad_per_s_vs_hookload_surface_N";
  const drillsim::Array* density = array_named(sink.store, base + "/density");
  const drillsim::Array* x = array_named(sink.store, base + "/x");
  const drillsim::Array* y = array_named(sink.store, base + "/y");
  REQUIRE(density != nullptr);
  REQUIRE(x != nullptr);
  REQUIRE(y != nullptr);
  CHECK(array_named(sink.store, base + "/density_stderr") != nullptr);
  CHECK(density->shape == std::vector<std::size_t>{12, 16});
  CHECK(density->unit == "1/(N rad/s)");
  CHECK(density->dimension_names == std::vector<std::string>{"bit_speed_rad_per_s", "hookload_surface_N"});
  CHECK(x->data.size() == 16);
  CHECK(x->unit == "N");
  CHECK(y->data.size() == 12);
  const double dx = x->data[1] - x->data[0], dy = y->data[1] - y->data[0];
  double integral = 0.0;
  for (double d : density->data) integral += d * dx * dy;
  CHECK(integral == Approx(1.0).epsilon(1e-9));
  REQUIRE(sink.store.plots.size() == 1);
  CHECK(sink.store.plots[0].map_array == base + "/density");
  CHECK(sink.store.plots[0].colour_label == "probability density (1/(N rad/s))");

  const std::vector<SampleSet> uneven = {{"a_m", "m", "", {1, 2, 3}}, {"b_m", "m", "", {1, 2}}};
  auto pair = make_plugin<PostProcessor>("histogram_2d", {{"x", std::string("a_m")}, {"y", std::string("b_m")}});
  const drillsim::Status status = pair->analyse(uneven, sink);
  CHECK_THAT(status.message(), Catch::Contains("same number of samples") && Catch::Contains("3 and 2"));
}
