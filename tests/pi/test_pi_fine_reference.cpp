// [pi][long] The path integration against the fine references of tests/pi/fine_reference.csv (docs/path-integration.md
// 6.2, 6.4): what agrees within 2 standard errors, asserted; what does not (one step from the leave point: the t2 x
// moments) is documented there with its measured z and is not asserted here. The Coulomb base case on the seed
// grid, one step per marked interval (the shipped config's PI), and both laws with 8 release sub-steps: several
// seconds, so "long:" (the reflection has its short tests in test_pi_reflection.cpp).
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

/// The t13 stick mass of the converged reference (the fine-step reference extrapolated in its own step,
/// docs/path-integration.md 6.1) and the standard error of 40,000 samples at that mass, sqrt(p (1 - p) / 40,000): the
/// bound is the (PI and MC agree within 2 se at 40,000 samples), so the reference's own uncertainty (0.00106,
/// 0.00123) is not the unit here; tests/pi/test_pi_shipped_exponential_stick_mass.sh holds the shipped exponential PI
/// to that tighter one.
FineReference converged_t13_with_se_of_40000(const std::map<std::string, FineReference>& refs, const std::string& law) {
  const double p = refs.at(law + ",13,stick_mass_converged").value;
  return FineReference{p, std::sqrt(p * (1.0 - p) / 40000.0)};
}

}  // namespace

TEST_CASE("long: PI against the fine references: Coulomb stick mass at t2..t13 and t2 speed moments within 2 se",
          "[pi][long]") {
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
  // With the drift-aware reflection (docs/path-integration.md 6.4) the t13 stick mass (0.5178: z = -1.34 in
  // 40,000-sample se against the converged reference) and the t2 speed moments agree too. Not asserted: the t2
  // mean x (z = +8.3) and std x (+3.3), which one step from the leave point cannot resolve (8 release sub-steps do,
  // below).
  const FineReference coulomb_t13 = converged_t13_with_se_of_40000(refs, "coulomb");
  CHECK(std::abs(mass[13] - coulomb_t13.value) < 2.0 * coulomb_t13.se);
  const auto& marks = study.sink.table_named("pi/marked_points");
  for (const std::string q : {"mean_v", "std_v"}) {
    const FineReference r = refs.at("coulomb,2," + q);
    INFO(q << " = " << column(marks, q)[2] << " against " << r.value << " +- " << r.se);
    CHECK(std::abs(column(marks, q)[2] - r.value) < 2.0 * r.se);
  }
}

TEST_CASE(
    "long: PI with 8 release sub-steps against the fine references: t2 moments and t1..t13 stick mass "
    "within 2 se, both friction laws",
    "[pi][long]") {
  const auto refs = read_fine_references();
  for (const std::string law : {"coulomb", "exponential"}) {
    INFO(law);
    FakeStudy study;
    Components c = base_case();
    study.single["model"] = c.model;
    study.single["bit_rock"] = c.bit;
    study.single["friction"] =
        law == "coulomb"
            ? c.friction
            : make_plugin<drillsim::FrictionLaw>(
                  "exponential", {{"stick_tolerance", tolerance_rad_s(0.003, text_omega_n())}, {"decay", 0.3}});
    study.random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
    const drillsim::Status status =
        make_plugin<drillsim::Solver>("path_integration", {{"stick_line_crossings", true}, {"release_substeps", 8}})
            ->run(study);
    REQUIRE(status);
    const auto& marks = study.sink.table_named("pi/marked_points");
    for (const std::string q : {"mean_x", "std_x", "mean_v", "std_v"}) {
      const FineReference r = refs.at(law + ",2," + q);
      INFO(q << " = " << column(marks, q)[2] << " against " << r.value << " +- " << r.se);
      CHECK(std::abs(column(marks, q)[2] - r.value) < 2.0 * r.se);
    }
    const auto& mass = column(marks, "stick_mass");
    const FineReference early = refs.at(law + ",2-12,stick_mass");
    for (std::size_t k = 2; k <= 12; ++k) CHECK(std::abs(mass[k] - early.value) < 2.0 * early.se);
    INFO("t13 stick mass " << mass[13]);
    const FineReference t13 = converged_t13_with_se_of_40000(refs, law);
    CHECK(std::abs(mass[13] - t13.value) < 2.0 * t13.se);
  }
}
