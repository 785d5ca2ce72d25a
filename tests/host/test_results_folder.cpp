// The results folder's publish step when another run's folder takes the name meanwhile: refused, never merged
// into nor replaced, and the temporary folder goes (the command-line scenarios in cli_safety.sh cannot time this).
#include <catch2/catch.hpp>
#include <fstream>
#include <random>

#include "results_folder.hpp"
#include "study_runner.hpp"
#include "support/text_search.hpp"

namespace {
namespace fs = std::filesystem;

struct ResultsScratch {
  ResultsScratch() {
    path = fs::temp_directory_path() / ("drillsim-results-folder-" + std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~ResultsScratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

void put_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }
std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("a results folder that appears while a run writes is neither merged into nor replaced",
          "[host][results_folder]") {
  const ResultsScratch scratch;
  const fs::path final_dir = scratch.path / "r";
  drillsim::host::ResultsFolder folder(final_dir);
  folder.create(false, {});
  put_text(folder.partial() / "summary.json", "ours");
  fs::create_directory(final_dir);  // another run published meanwhile
  put_text(final_dir / "summary.json", "theirs");
  try {
    folder.publish(false, {});
    FAIL("published over another run's folder");
  } catch (const drillsim::host::RunError& error) {
    CHECK(drillsim::test::contains(error.what(), "appeared while this run was writing"));
  }
  CHECK(text_of(final_dir / "summary.json") == "theirs");
  CHECK(std::distance(fs::directory_iterator(final_dir), fs::directory_iterator()) == 1);
  CHECK_FALSE(folder.discard());
  CHECK_FALSE(fs::exists(folder.partial()));
}

TEST_CASE("with --force the new folder is swapped in whole, and only over a folder drillsim wrote",
          "[host][results_folder]") {
  const ResultsScratch scratch;
  const fs::path final_dir = scratch.path / "r";
  fs::create_directory(final_dir);
  put_text(final_dir / "run.json", "{\"drillsim_version\": \"0.1.0\"}");
  put_text(final_dir / "old.csv", "old");
  {
    drillsim::host::ResultsFolder folder(final_dir);
    folder.create(true, {});
    put_text(folder.partial() / "run.json", "{\"drillsim_version\": \"0.1.0\", \"new\": 1}");
    folder.publish(true, {});
    CHECK(text_of(final_dir / "run.json").find("\"new\"") != std::string::npos);
    CHECK_FALSE(fs::exists(final_dir / "old.csv"));  // replaced whole, not merged
    CHECK_FALSE(fs::exists(folder.partial()));
  }
  drillsim::host::ResultsFolder folder(final_dir);
  folder.create(true, {});
  fs::remove(final_dir / "run.json");  // meanwhile the folder stopped being drillsim's
  put_text(final_dir / "notes.txt", "mine");
  CHECK_THROWS_AS(folder.publish(true, {}), drillsim::host::RunError);
  CHECK(text_of(final_dir / "notes.txt") == "mine");
  CHECK_FALSE(folder.discard());
  CHECK_FALSE(fs::exists(folder.partial()));
}
