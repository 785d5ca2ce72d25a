// results.h5 holds the tables too (issue 17, item 6): a study without arrays (torque and drag) still gets
// one, every column a dataset with its unit.
#include <H5Cpp.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "support/plugin_fixture.hpp"

namespace {

struct TablesScratch {
  TablesScratch() {
    std::string pattern = (std::filesystem::temp_directory_path() / "drillsim-h5tables-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~TablesScratch() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  std::filesystem::path path;
};

}  // namespace

TEST_CASE("hdf5 writer: every table column under tables/, with its unit; tables alone make a file", "[post][hdf5]") {
  TablesScratch scratch;
  drillsim::ResultStore store;
  store.tables.push_back({"deterministic/hoisting_profile",
                          "hoisting profile",
                          {{"measured_depth", "m", {0.0, 850.0, 1700.0}},
                           {"axial_force_deterministic", "N", {1225018.0, 500.5, 0.0}},
                           {"deg/30m", "1", {1.0, 2.0, 3.0}},
                           {"measured_depth", "ft", {0.0, 1.0, 2.0}}}});
  drillsim::WriteReport report;
  const auto writer = drillsim::test::make_plugin<drillsim::PostProcessor>("hdf5");
  REQUIRE(writer->write(store, scratch.path.string(), report).is_ok());
  CHECK(report.files == std::vector<std::string>{"results.h5"});
  H5::H5File file((scratch.path / "results.h5").string(), H5F_ACC_RDONLY);
  auto text = [](const H5::DataSet& d, const char* name) {
    const H5::Attribute a = d.openAttribute(name);
    std::string value;
    a.read(a.getStrType(), value);
    return value;
  };
  const H5::DataSet force = file.openDataSet("tables/deterministic/hoisting_profile/axial_force_deterministic");
  std::vector<double> values(3);
  force.read(values.data(), H5::PredType::NATIVE_DOUBLE);
  CHECK(values == store.tables[0].columns[1].values);  // bit-exact
  CHECK(text(force, "unit") == "N");
  CHECK(text(force, "doc") == "hoisting profile");
  CHECK(text(force, "column") == "1");
  CHECK(text(file.openDataSet("tables/deterministic/hoisting_profile/deg_30m"), "column") == "2");
  CHECK(text(file.openDataSet("tables/deterministic/hoisting_profile/measured_depth_2"), "unit") == "ft");
}
