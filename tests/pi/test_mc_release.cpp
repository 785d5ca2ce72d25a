// [pi] The Monte Carlo solver's release interval (t1 -> t2) against an independent fine-step reference
// (docs/path-integration.md section 2.2): right after the leave the Coulomb paths return to u = 0 again and again,
// where the rock cannot hold the bit (eq 4.21) and the reversed friction (eq 4.8) pushes them back. The reference is
// tests/pi/release_reference.py (numpy Euler-Maruyama of eqs 4.22, 4.8 with the sgn(u) friction, 16,000 steps per
// interval, 40,000 paths, seed 11): mean x 2.693202, std x 0.003430, mean x' 0.191974, std x' 0.018585.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>

#include "pi/mc_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using drillsim::test::make_plugin;

struct Reference {
  const char* name;
  double value, se;  // the reference's own sampling error: 40,000 paths
};

}  // namespace

TEST_CASE("MC release interval: the t2 moments at 0.0015 s agree with a fine-step Euler-Maruyama reference",
          "[pi][sdof]") {
  const Components c = base_case();
  FakeStudy study;
  fill_base_case_study(study, c);
  constexpr std::int64_t samples = 40000;
  auto solver = make_plugin<drillsim::Solver>(
      "stick_slip_monte_carlo",
      {{"samples", samples}, {"duration", 0.3}, {"time_step", 0.0015}, {"stick_line_crossings", true}});
  REQUIRE(solver->run(study));
  const auto& m = study.sink.table_named("mc/marked_points");
  constexpr std::size_t t2 = 2;
  // Measured (CLI seed 20180127) before the reflection at u = 0 (block_simulation reflect_at_zero): mean x 7 se
  // and mean x' 3.8 se above the reference, converging as sqrt(step); after it: 2.1, 1.1, -1.0, -1.2 se.
  // k = 3.5 standard errors of the difference (the Monte Carlo's and the reference's, independent): halving the
  // push L moves mean x to z = 3.9.
  for (const Reference r : {Reference{"mean_x", 2.693202, 1.7e-5}, Reference{"std_x", 0.003430, 1.2e-5},
                            Reference{"mean_v", 0.191974, 9.3e-5}, Reference{"std_v", 0.018585, 6.5e-5}}) {
    const double value = column(m, r.name)[t2], se = column(m, std::string(r.name) + "_stderr")[t2];
    const double z = (value - r.value) / std::sqrt(se * se + r.se * r.se);
    CAPTURE(r.name, value, r.value, se, z);
    CHECK(std::abs(z) < 3.5);
  }
}
