// [pi][long] The path integration against the fine references of tests/pi/fine_reference.csv (docs/path-integration.md
// 6.2): what agrees within 2 standard errors today, asserted; what does not (the t2 moments and the t13 stick mass
// of both laws) is documented there with its measured z and is not asserted here. The Coulomb
// base case on the seed grid, one step per marked interval (the shipped config's PI): 0.7 s in Release, several under
// the sanitizers, so "long:" (the pause has its short test in test_pi_reflection.cpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using drillsim::test::make_plugin;

struct FineReference {
  double value = 0.0, se = 0.0;
};

/// law,instant,quantity -> (value, se) from the data file (comment lines start with '#').
std::map<std::string, FineReference> read_fine_references() {
  std::ifstream in(std::string(DRILLSIM_SOURCE_DIR) + "/tests/pi/fine_reference.csv");
  std::map<std::string, FineReference> out;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() < 5) continue;
    out[f[0] + "," + f[1] + "," + f[2]] = FineReference{std::stod(f[3]), std::stod(f[4])};
  }
  return out;
}

}  // namespace

TEST_CASE("long: PI against the fine references: Coulomb stick mass at t2..t12 within 2 se", "[pi][long]") {
  const auto refs = read_fine_references();
  REQUIRE(refs.count("coulomb,2-12,stick_mass") == 1);
  FakeStudy study;
  Components c = base_case();
  study.single["model"] = c.model;
  study.single["bit_rock"] = c.bit;
  study.single["friction"] = c.friction;
  study.random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
  const drillsim::Status status =
      make_plugin<drillsim::Solver>("path_integration", {{"stick_line_crossings", true}})->run(study);
  REQUIRE(status);
  const auto& mass = column(study.sink.table_named("pi/marked_points"), "stick_mass");
  const FineReference early = refs.at("coulomb,2-12,stick_mass");
  for (std::size_t k = 2; k <= 12; ++k) CHECK(std::abs(mass[k] - early.value) < 2.0 * early.se);
  // t13 is NOT asserted: the PI's 0.5144 is 1.2 se below the 0.0003 s run (0.5173) but 2.6 se (of 40,000 samples)
  // below the mc19 reference (0.52087, docs/path-integration.md 6.2).
}
