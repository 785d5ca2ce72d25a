// results.h5 stands alone (issue 17, item 6): dimension scales for the axes, numeric attributes with units,
// and the run's metadata the host adds once run.json is known (host/src/results_metadata.cpp).
#include <H5Cpp.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "results_metadata.hpp"
#include "support/plugin_fixture.hpp"

namespace {

struct MetadataScratch {
  MetadataScratch() {
    std::string pattern = (std::filesystem::temp_directory_path() / "drillsim-h5meta-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~MetadataScratch() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  std::filesystem::path path;
};

std::string text_attribute(const H5::H5Object& object, const char* name) {
  const H5::Attribute a = object.openAttribute(name);
  std::string value;
  a.read(a.getStrType(), value);
  return value;
}

double number_attribute(const H5::H5Object& object, const char* name) {
  const H5::Attribute a = object.openAttribute(name);
  REQUIRE(a.getTypeClass() == H5T_FLOAT);
  double value = 0.0;
  a.read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

drillsim::ResultStore density_store() {
  drillsim::ResultStore store;
  store.arrays.push_back({"density/time", "s", "output instants", {3}, {"time"}, {0.1, 0.2, 0.3}, {}});
  store.arrays.push_back({"density/angle", "rad", "cell centres", {2}, {"angle"}, {-1.0, 1.0}, {}});
  store.arrays.push_back({"density/slip",
                          "1/(rad rad/s)",
                          "density",
                          {3, 2},
                          {"time", "angle"},
                          {1, 2, 3, 4, 5, 6},
                          {{"time", "0.25"}, {"time_unit", "s"}, {"equation", "3.10"}}});
  // Scales from an enclosing group; a dimension without a 1-D array of its name (or of another length) stays bare.
  store.arrays.push_back({"pi/x", "1", "cell centres along x", {2}, {"x"}, {0.25, 0.75}, {}});
  store.arrays.push_back({"pi/v", "1", "too short for the density's v", {1}, {"v"}, {0.0}, {}});
  store.arrays.push_back({"pi/density/point_03", "1", "joint density", {3, 2}, {"v", "x"}, {1, 2, 3, 4, 5, 6}, {}});
  return store;
}

}  // namespace

TEST_CASE("hdf5 writer: dimension scales attached from the dimension names, numbers with units", "[post][hdf5]") {
  MetadataScratch scratch;
  const drillsim::ResultStore store = density_store();
  drillsim::WriteReport report;
  const auto writer = drillsim::test::make_plugin<drillsim::PostProcessor>("hdf5");
  REQUIRE(writer->write(store, scratch.path.string(), report).is_ok());
  H5::H5File file((scratch.path / "results.h5").string(), H5F_ACC_RDONLY);
  const H5::DataSet slip = file.openDataSet("density/slip"), time = file.openDataSet("density/time"),
                    angle = file.openDataSet("density/angle");
  CHECK(H5DSis_scale(time.getId()) > 0);
  CHECK(H5DSis_scale(angle.getId()) > 0);
  CHECK(H5DSis_scale(slip.getId()) == 0);
  CHECK(H5DSis_attached(slip.getId(), time.getId(), 0) > 0);
  CHECK(H5DSis_attached(slip.getId(), angle.getId(), 1) > 0);
  CHECK(H5DSis_attached(slip.getId(), angle.getId(), 0) == 0);
  char name[16] = {};
  REQUIRE(H5DSget_scale_name(time.getId(), name, sizeof name) > 0);
  CHECK(std::string(name) == "time");

  const H5::DataSet pi = file.openDataSet("pi/density/point_03"), x = file.openDataSet("pi/x"),
                    v = file.openDataSet("pi/v");
  CHECK(H5DSis_attached(pi.getId(), x.getId(), 1) > 0);
  CHECK(H5DSget_num_scales(pi.getId(), 0) <= 0);  // pi/v has 1 value, the dimension 3
  CHECK(H5DSis_scale(v.getId()) == 0);

  // An attribute with a companion <key>_unit is a double; others stay text ("3.10" is an equation number).
  CHECK(number_attribute(slip, "time") == 0.25);
  CHECK(text_attribute(slip, "time_unit") == "s");
  CHECK(text_attribute(slip, "equation") == "3.10");
}

TEST_CASE("hdf5 writer refuses a value with a unit that is not a number", "[post][hdf5]") {
  MetadataScratch scratch;
  drillsim::ResultStore store;
  store.arrays.push_back({"a", "m", "", {1}, {}, {1.0}, {{"time", "soon"}, {"time_unit", "s"}}});
  drillsim::WriteReport report;
  const auto writer = drillsim::test::make_plugin<drillsim::PostProcessor>("hdf5");
  const drillsim::Status status = writer->write(store, scratch.path.string(), report);
  CHECK_FALSE(status.is_ok());
  CHECK_THAT(status.message(), Catch::Contains("'time'") && Catch::Contains("'soon'"));
  CHECK_FALSE(std::filesystem::exists(scratch.path / "results.h5"));
}

TEST_CASE("results.h5 gets the run's metadata, the case and the sweep point on their groups", "[post][hdf5]") {
  MetadataScratch scratch;
  drillsim::ResultStore store;
  for (const char* name : {"base/point_00/a", "base/point_01/a"})
    store.arrays.push_back({name, "m", "", {1}, {}, {1.0}, {}});
  drillsim::WriteReport report;
  const auto writer = drillsim::test::make_plugin<drillsim::PostProcessor>("hdf5");
  REQUIRE(writer->write(store, scratch.path.string(), report).is_ok());

  drillsim::host::StudyPlan plan;
  plan.name = "metadata";
  plan.description = "two points";
  plan.seed = 18446744073709551557ull;  // beyond a double's 53 bits: stored as an unsigned 64-bit integer
  plan.has_cases = true;
  plan.has_sweep = true;
  plan.resolved_toml = "[study]\nname = \"metadata\"\n";
  drillsim::host::CasePlan case_plan;
  case_plan.name = "base";
  for (double value : {1.5, 2.5}) {
    drillsim::host::SweepPoint point;
    point.numeric = {{"solver.x", value}};
    point.labels = {{"solver.law", "coulomb"}};
    case_plan.points.push_back(point);
  }
  plan.cases.push_back(case_plan);
  drillsim::host::stamp_results_h5(scratch.path, plan);

  H5::H5File file((scratch.path / "results.h5").string(), H5F_ACC_RDONLY);
  const H5::Group root = file.openGroup("/");
  CHECK(text_attribute(root, "study") == "metadata");
  CHECK(text_attribute(root, "config") == plan.resolved_toml);
  CHECK_FALSE(root.attrExists("start_time_utc"));  // byte-identical files for any layout: times are in run.json
  CHECK_FALSE(text_attribute(root, "drillsim_version").empty());
  CHECK(root.attrExists("git_revision"));
  const H5::Attribute seed = root.openAttribute("seed");
  unsigned long long stored = 0;
  seed.read(H5::PredType::NATIVE_ULLONG, &stored);
  CHECK(stored == plan.seed);
  CHECK_FALSE(root.attrExists("case"));  // with [cases] the case is on its group
  CHECK(text_attribute(file.openGroup("base"), "case") == "base");
  const H5::Group second = file.openGroup("base/point_01");
  const H5::Attribute point = second.openAttribute("sweep_point");
  unsigned long long index = 99;
  point.read(H5::PredType::NATIVE_ULLONG, &index);
  CHECK(index == 1);
  CHECK(number_attribute(second, "solver.x") == 2.5);
  CHECK(second.attrExists("solver.x_unit"));
  CHECK(text_attribute(second, "solver.law") == "coulomb");
  CHECK(text_attribute(second, "case") == "base");
}
