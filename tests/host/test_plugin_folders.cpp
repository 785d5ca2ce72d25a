// Plugin folders: only *.drillsim.so files are opened, and a library whose drillsim_plugin_info has the wrong
// shape is refused before anything in it is called (each of these fixtures crashed the host with SIGSEGV).
#include <catch2/catch.hpp>

#include "plugin_registry.hpp"
#include "support/text_search.hpp"

namespace {
std::string shape_error(const std::string& folder) {
  drillsim::host::PluginRegistry registry;
  try {
    registry.load_directories({std::string(DRILLSIM_FIXTURE_DIR) + "/" + folder});
  } catch (const drillsim::host::PluginError& error) {
    return error.what();
  }
  return {};
}
}  // namespace

TEST_CASE("a drillsim_plugin_info of the wrong shape is refused without calling it", "[host][loader]") {
  using drillsim::test::contains;
  const std::string function = shape_error("wrong_shape_1");
  INFO(function);
  CHECK(contains(function, "fixture_wrong_shape_1.drillsim.so"));
  CHECK(contains(function, "drillsim_plugin_info is a function"));
  const std::string variable = shape_error("wrong_shape_2");
  INFO(variable);
  CHECK(contains(variable, "has the wrong shape: expected a pointer (an object of 8 bytes)"));
  CHECK(contains(variable, "4 bytes"));
  const std::string data = shape_error("wrong_shape_3");
  INFO(data);
  CHECK(contains(data, "does not point to code in the library"));
}

TEST_CASE("a plugin folder's other libraries and files named *.so are not opened", "[host][loader]") {
  drillsim::host::PluginRegistry registry;
  REQUIRE_NOTHROW(registry.load_directories({DRILLSIM_TEST_PLUGIN_DIR, std::string(DRILLSIM_FIXTURE_DIR) + "/stray"}));
  CHECK(registry.find(drillsim::PluginKind::random_input, "white_noise").name == "white_noise");
  try {
    (void)registry.find(drillsim::PluginKind::random_input, "stray");
    FAIL("no error");
  } catch (const drillsim::host::PluginError& error) {
    INFO(error.what());
    CHECK(drillsim::test::contains(error.what(), "in the plugin folders were not opened"));
  }
}
