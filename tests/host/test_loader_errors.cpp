// One fixture per loader error: each message must name the file and say what is wrong; and the indexed built-in
// folder (opened plugin by plugin) keeps the checks of a folder loaded whole.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>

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

namespace {
/// A scratch built-in folder: white_noise.drillsim.so copied from the test build, under `file_name`, and a file
/// that is no library, named like a plugin (opening it fails).
std::filesystem::path scratch_builtin(const std::string& tag, const std::string& file_name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("drillsim-indexed-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(DRILLSIM_TEST_PLUGIN_DIR) / "white_noise.drillsim.so", dir / file_name);
  std::FILE* garbage = std::fopen((dir / "garbage.drillsim.so").c_str(), "w");
  REQUIRE(garbage != nullptr);
  std::fputs("not a library\n", garbage);
  std::fclose(garbage);
  return dir;
}
}  // namespace

TEST_CASE("an indexed built-in folder opens a library only when its name is looked up", "[host][loader]") {
  const auto dir = scratch_builtin("lazy", "white_noise.drillsim.so");
  PluginRegistry registry;
  registry.index_builtin_directory(dir);  // opens nothing: the garbage file is not touched yet
  CHECK(registry.find(drillsim::PluginKind::random_input, "white_noise").version == "1.0.0");
  CHECK(registry.entries_named("white_noise").size() == 1);
  // Listing the names opens the rest, so the broken file is reported, as when the folder is loaded whole.
  try {
    (void)registry.names(drillsim::PluginKind::random_input);
    FAIL("the broken library was not opened by the listing");
  } catch (const PluginError& error) {
    CHECK(contains(error.what(), "cannot load plugin library"));
    CHECK(contains(error.what(), "garbage.drillsim.so"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("an indexed built-in library must be named after its plugin", "[host][loader]") {
  const auto dir = scratch_builtin("named", "noise.drillsim.so");
  PluginRegistry registry;
  registry.index_builtin_directory(dir);
  try {
    (void)registry.find(drillsim::PluginKind::random_input, "noise");
    FAIL("a library named otherwise than its plugin was accepted");
  } catch (const PluginError& error) {
    CHECK(contains(error.what(), "noise.drillsim.so' declares the name 'white_noise'"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("a duplicate of an indexed built-in plugin in another folder is refused when the name is looked up",
          "[host][loader]") {
  PluginRegistry registry;
  registry.index_builtin_directory(DRILLSIM_TEST_PLUGIN_DIR);
  registry.load_directories({fixtures + "/duplicate"});
  try {
    (void)registry.find(drillsim::PluginKind::random_input, "white_noise");
    FAIL("the duplicate was not found");
  } catch (const PluginError& error) {
    CHECK(contains(error.what(), "two random_input plugins are named 'white_noise'"));
    CHECK(contains(error.what(), "duplicate/fixture_duplicate.drillsim.so"));
  }
}

TEST_CASE("every built-in plugin's library is named after the plugin", "[host][loader]") {
  PluginRegistry registry;
  registry.index_builtin_directory(DRILLSIM_TEST_PLUGIN_DIR);
  const auto all = registry.entries();  // opens each through the index, which checks the file name
  CHECK(all.size() >= 40);
  for (const auto* entry : all) CHECK(entry->path.filename().string() == entry->name + ".drillsim.so");
}
