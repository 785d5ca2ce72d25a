// One fixture per loader error: each message must name the file and say what is wrong.
#include <catch2/catch.hpp>

#include "plugin_registry.hpp"
#include "support/text_search.hpp"

using drillsim::host::PluginError;
using drillsim::host::PluginRegistry;

using drillsim::test::contains;

namespace {
std::string load_error(const std::vector<std::filesystem::path>& dirs) {
  PluginRegistry registry;
  try {
    registry.load_directories(dirs);
  } catch (const PluginError& error) {
    return error.what();
  }
  return {};
}
const std::string fixtures = DRILLSIM_FIXTURE_DIR;
}  // namespace

TEST_CASE("built-in plugins load and every library is loaded once", "[host][loader]") {
  PluginRegistry registry;
  registry.load_directories({DRILLSIM_TEST_PLUGIN_DIR, DRILLSIM_TEST_PLUGIN_DIR});  // the same folder twice
  const auto& entry = registry.find(drillsim::PluginKind::random_input, "white_noise");
  CHECK(entry.version == "1.0.0");
  CHECK(entry.description != nullptr);
  const long before = entry.library.use_count();
  {
    auto object = registry.create(entry, [] {
      drillsim::ParameterSet p;
      p.set("S0", 1.0);
      p.set("mean", 0.0);
      p.set("unit", std::string("1"));
      return p;
    }());
    CHECK(entry.library.use_count() == before + 1);  // the object co-owns its library
  }
  CHECK(entry.library.use_count() == before);
}

TEST_CASE("an ABI mismatch is refused naming the field", "[host][loader]") {
  const std::string e = load_error({fixtures + "/abi_version"});
  CHECK(contains(e, "abi_version expected " + std::to_string(drillsim::abi_version) + ", found " +
                        std::to_string(drillsim::abi_version + 1)));
  CHECK(contains(e, "fixture_incompatible_abi_version.drillsim.so"));
}

TEST_CASE("a plugin built for an older SDK is told to rebuild", "[host][loader]") {
  const std::string e = load_error({fixtures + "/old_abi_version"});
  CHECK(contains(e, "was built for an older drillsim SDK (abi_version " + std::to_string(drillsim::abi_version - 1) +
                        ", this host has " + std::to_string(drillsim::abi_version)));
  CHECK(contains(e, "must be rebuilt against this SDK"));
  CHECK(contains(e, "fixture_incompatible_old_abi_version.drillsim.so"));
}

TEST_CASE("a build-fingerprint mismatch is refused naming the field", "[host][loader]") {
  const std::string eigen = load_error({fixtures + "/eigen_align"});
  CHECK(contains(eigen, "EIGEN_MAX_ALIGN_BYTES expected"));
  CHECK(contains(eigen, "fixture_incompatible_eigen_align.drillsim.so"));
  const std::string cxx11 = load_error({fixtures + "/cxx11_abi"});
  CHECK(contains(cxx11, "_GLIBCXX_USE_CXX11_ABI expected 1, found 2"));
}

TEST_CASE("a library that does not load is refused with the loader's message", "[host][loader]") {
  const std::string e = load_error({fixtures + "/not_a_library"});
  CHECK(contains(e, "cannot load plugin library"));
  CHECK(contains(e, "garbage.drillsim.so"));
  INFO(e);
  CHECK(contains(e, "invalid ELF header"));  // dlerror's own words
}

TEST_CASE("two plugins with the same kind and name are refused naming both files", "[host][loader]") {
  const std::string e = load_error({DRILLSIM_TEST_PLUGIN_DIR, fixtures + "/duplicate"});
  CHECK(contains(e, "two random_input plugins are named 'white_noise'"));
  CHECK(contains(e, "plugins/white_noise.drillsim.so"));
  CHECK(contains(e, "duplicate/fixture_duplicate.drillsim.so"));
}

TEST_CASE("an unknown plugin lists the valid names and the nearest", "[host][loader]") {
  PluginRegistry registry;
  registry.load_directories({DRILLSIM_TEST_PLUGIN_DIR});
  try {
    (void)registry.find(drillsim::PluginKind::random_input, "whitenoise");
    FAIL("no error");
  } catch (const PluginError& error) {
    const std::string e = error.what();
    CHECK(contains(e, "unknown random_input plugin 'whitenoise' (did you mean 'white_noise'?)"));
    CHECK(contains(e, "valid names: "));
    CHECK(contains(e, "gaussian"));
  }
  CHECK(contains(load_error({"/nonexistent/plugins"}), "plugin folder '/nonexistent/plugins' does not exist"));
}
