// [pi] The path integration's first-passage (slip-duration) distribution and its quantiles (issue 19 item 2;
// docs/path-integration.md 6.6): `first_passage_end` marches past t13, F(t) is the probability that has entered
// stick since the leave t1 after every step (stuck mass, plus the at most 1e-6 of it released again), and the
// quantiles pi.slip_duration_s.p10/p50/p90 interpolate F linearly between the step instants.
//
// Short: on a coarse grid, the quantiles against the test's own linear interpolation of the pi/balance table's
// stuck column (the engine's StepReport::stick_mass), and the refusals of a first_passage_end too short for p10 or
// past the first re-release. Long: substeps 1, 2, 4 on a grid that resolves the kernel of the shortest step,
// first order or better per halving, and the first-order extrapolation against the Monte Carlo's quantiles.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <map>
#include <string>
#include <vector>

#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace slip_quantiles {

using namespace drillsim::test::sdof;
using drillsim::test::make_plugin;

constexpr double base_noise_density = 2e-4;  // S0 of the base case (eq 4.22)

struct QuantileRun {
  FakeStudy study;
  drillsim::Status status;
};

/// The base case (Coulomb law, deterministic mu1) by `solver_name` with the given solver parameters.
void run_case(QuantileRun& r, const std::string& solver_name, const std::map<std::string, drillsim::Value>& solver) {
  Components c = base_case();
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = c.friction;
  r.study.random.emplace_back("kinetic_friction",
                              make_plugin<drillsim::RandomInput>("white_noise", {{"S0", base_noise_density}}));
  r.status = make_plugin<drillsim::Solver>(solver_name, solver)->run(r.study);
}

/// The path integration on x in [1.7, 2.8], x' in [-0.8, 0.45] (the slip stage's support, tests/pi/
/// crossing_convergence.sh) with the shipped config's crossings and release sub-steps.
std::map<std::string, drillsim::Value> pi_settings(std::int64_t x_cells, std::int64_t v_cells, std::int64_t substeps,
                                                   double first_passage_end, std::int64_t release_substeps = 8) {
  return {{"x_min", 1.7},
          {"x_max", 2.8},
          {"x_cells", x_cells},
          {"v_min", -0.8},
          {"v_max", 0.45},
          {"v_cells", v_cells},
          {"stick_line_crossings", true},
          {"release_substeps", release_substeps},
          {"release_x_cells", std::int64_t{300}},
          {"substeps", substeps},
          {"first_passage_end", first_passage_end}};
}

const char* const levels[] = {"p10", "p50", "p90"};
constexpr double level_values[] = {0.1, 0.5, 0.9};

}  // namespace slip_quantiles

using namespace slip_quantiles;

TEST_CASE("path_integration slip-duration quantiles: the stuck mass after every step, linear between steps", "[pi]") {
  QuantileRun r;
  run_case(r, "path_integration", pi_settings(80, 40, 1, 1.3, 0));
  INFO(r.status.message());
  REQUIRE(r.status);
  const MemoryResults& s = r.study.sink;
  const double t1 = s.at("pi.leave_time"), time_scale = 1.0 / s.at("omega_n_rad_s");
  // The reference curve: F(t1) = 0 (everything leaves at t1) and the engine's stuck mass after every step after t1
  // (pi/balance "stick"; no release window here, so every step is in the table).
  const auto& balance = s.table_named("pi/balance");
  const auto& t = column(balance, "t");
  const auto& stuck = column(balance, "stick");
  std::vector<double> times = {t1}, masses = {0.0};
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > t1 + 1e-9) {
      times.push_back(t[k]);
      masses.push_back(stuck[k]);
    }
  // Entered once: nothing re-released by the end, and the curve is non-decreasing.
  CHECK(s.at("pi.slip_duration_s.re_released") <= 1e-6);
  for (std::size_t k = 1; k < masses.size(); ++k) CHECK(masses[k] >= masses[k - 1] - 1e-15);
  CHECK(s.at("pi.slip_duration_s.entered") == Approx(masses.back()).margin(1e-6));
  // At t13 the stuck mass is the stick mass (no point mass waits on the line to slip).
  const double t13 = t1 + 12.0 * s.at("pi.marked_interval");
  const auto at13 = std::find_if(times.begin(), times.end(), [&](double x) { return std::abs(x - t13) < 1e-9; });
  REQUIRE(at13 != times.end());
  CHECK(masses[static_cast<std::size_t>(at13 - times.begin())] == Approx(s.at("pi.stick_mass.point_13")).margin(1e-12));
  for (int q = 0; q < 3; ++q) {
    INFO(levels[q]);
    double expected = NAN;
    for (std::size_t k = 1; k < times.size() && std::isnan(expected); ++k)
      if (masses[k] >= level_values[q])
        expected =
            times[k - 1] + (level_values[q] - masses[k - 1]) / (masses[k] - masses[k - 1]) * (times[k] - times[k - 1]);
    REQUIRE(std::isfinite(expected));
    CHECK(s.at(std::string("pi.slip_duration_s.") + levels[q]) == Approx((expected - t1) * time_scale).epsilon(1e-12));
  }
  // The curve has not reached 1 - 1e-3 by 1.3 s (0.993 on the shipped grid): the mean would be truncated.
  CHECK(s.at("pi.slip_duration_s.entered") < 0.999);
  CHECK(s.scalars.count("pi.slip_duration_s.mean") == 0);
}

TEST_CASE("path_integration first_passage_end: refused when too short for p10 or past the first re-release", "[pi]") {
  QuantileRun early;
  run_case(early, "path_integration", pi_settings(80, 40, 1, 0.5, 0));  // the curve reaches 0.5 by t13 only
  INFO(early.status.message());
  REQUIRE_FALSE(early.status);
  CHECK(early.status.message().find("first_passage_end") != std::string::npos);
  CHECK(early.status.message().find("p90") != std::string::npos);  // the run goes on to t13: 0.51 there
  QuantileRun late;
  // Mass that enters at t13 is released again about 0.2 s later (the deterministic stick duration).
  run_case(late, "path_integration", pi_settings(80, 40, 1, 1.6, 0));
  REQUIRE_FALSE(late.status);
  CHECK(late.status.message().find("released again") != std::string::npos);
}

// Substeps 1, 2, 4 of the marked interval (0.101 s, 0.051 s, 0.025 s) on one grid whose x nodes resolve the
// shortest step's kernel (520 cells on [1.7, 2.8]: sigma_x / node gap >= 0.6 at substeps 4, docs/path-integration.md
// 8.1). Measured (s): p10 1.131063, 1.169103, 1.172267; p50 1.208861, 1.210537, 1.210999; p90 1.293809, 1.259140,
// 1.256913: changes per halving shrink by 12.0, 3.63 and 15.6 (linear interpolation of a smooth F is O(step^2) once
// the step is below the distribution's width, 0.03-0.04 s; the substeps-1 step is wider than that). Asserted: ratio
// >= 1.9 (first order or better), and the first-order extrapolation 2 q(4) - q(2), whose error a first-order method
// bounds, within k = 2 standard errors (Monte Carlo quantile se, 10,000 samples) of the Monte Carlo at the shipped
// step 0.0015 s. Measured: 1.17543 / 1.21146 / 1.25469 against 1.17608 (0.00042) / 1.21109 (0.00038) / 1.25417
// (0.00064) from the shipped config (1.5, 1.0, 0.8 se). Substeps 4 alone is 9 se (p10) and 4 se (p90) off.
// Hidden ([.]: not run by .ci/run, whose 30-minute budget its 73 s of CPU would break): run it with
// `build/bin/drillsim_tests "[manual]"` (docs/testing.md).
TEST_CASE(
    "manual: path_integration slip-duration quantiles converge at first order in the step and meet the Monte "
    "Carlo",
    "[pi][.][manual]") {
  double q[3][3] = {};  // [substeps 1, 2, 4][p10, p50, p90], s
  for (int level = 0; level < 3; ++level) {
    QuantileRun r;
    run_case(r, "path_integration", pi_settings(520, 100, std::int64_t{1} << level, 1.3));
    INFO(r.status.message());
    REQUIRE(r.status);
    CHECK(r.study.sink.at("pi.slip_duration_s.re_released") <= 1e-6);
    for (int k = 0; k < 3; ++k) q[level][k] = r.study.sink.at(std::string("pi.slip_duration_s.") + levels[k]);
  }
  QuantileRun mc;
  // 5 s: every sample enters stick again (slip durations 1.1-2.9 s), so the first slip durations are one per sample.
  run_case(
      mc, "stick_slip_monte_carlo",
      {{"samples", std::int64_t{10000}}, {"duration", 5.0}, {"time_step", 0.0015}, {"stick_line_crossings", true}});
  INFO(mc.status.message());
  REQUIRE(mc.status);
  const auto& slip = mc.study.sink.set_named("slip_duration_s").values;
  REQUIRE(slip.size() == 10000);
  const drillsim::stats::Percentiles p =
      drillsim::stats::percentiles(slip.data(), slip.size(), {level_values[0], level_values[1], level_values[2]});
  for (int k = 0; k < 3; ++k) {
    INFO(levels[k] << ": PI " << q[0][k] << " " << q[1][k] << " " << q[2][k] << ", MC " << p.values[k] << " +- "
                   << p.standard_errors[k]);
    const double first = q[1][k] - q[0][k], second = q[2][k] - q[1][k];
    CHECK(std::abs(first) >= 1.9 * std::abs(second));
    const double extrapolated = 2.0 * q[2][k] - q[1][k];
    CHECK(std::abs(extrapolated - p.values[k]) <= 2.0 * p.standard_errors[k]);
  }
}

// The same order on grids cheap enough for .ci/run's Release pass: each level on the coarsest x grid that resolves
// its own step's kernel (130, 260, 420 cells on [1.7, 2.8]: sigma_x / node gap 0.55, 0.60, 0.51; the last warns,
// above the 0.45 refusal, docs/path-integration.md 8.1) and 40 x' cells. Measured (s): p10 1.130817, 1.169024,
// 1.172025 (changes per halving shrink by 12.7; 12.0 on the 520 x 100 grid of the manual test), p90 1.293452,
// 1.258832, 1.256756 (16.7; 15.6 there). The grid error, against the 520 x 100 values, is at most 2.5e-4 (p10) and
// 3.6e-4 (p90), a twelfth and a sixth of the last change (3.0e-3, 2.1e-3): asserted below a quarter of it, so the
// ratio is the step's. Not resolved here: p50 (grid errors -1.2e-3, -5.7e-4, -2.9e-4 against changes of 2.3e-3 and
// 7.5e-4) and the stick mass at t13 (grid error about 9e-3 against step changes of 1e-3; docs 6.6). The sanitizer
// pass runs the same code (the solver's quantile read-out) through the 80 x 40 tests above.
TEST_CASE("long: path_integration slip-duration p10 and p90 converge at first order in the step on cheap grids",
          "[pi][long]") {
  const std::int64_t x_cells[3] = {130, 260, 420};
  // The 520 x 100 grid's quantiles (the manual test's runs, docs/path-integration.md 6.6): [substeps][p10, p90].
  constexpr double fine[3][2] = {{1.131063, 1.293809}, {1.169103, 1.259140}, {1.172267, 1.256913}};
  double q[3][2] = {};  // [substeps 1, 2, 4][p10, p90], s
  for (int level = 0; level < 3; ++level) {
    QuantileRun r;
    run_case(r, "path_integration", pi_settings(x_cells[level], 40, std::int64_t{1} << level, 1.3));
    INFO(r.status.message());
    REQUIRE(r.status);
    CHECK(r.study.sink.at("pi.slip_duration_s.re_released") <= 1e-6);
    q[level][0] = r.study.sink.at("pi.slip_duration_s.p10");
    q[level][1] = r.study.sink.at("pi.slip_duration_s.p90");
  }
  for (int k = 0; k < 2; ++k) {
    INFO((k == 0 ? "p10" : "p90") << ": " << q[0][k] << " " << q[1][k] << " " << q[2][k]);
    const double first = q[1][k] - q[0][k], second = q[2][k] - q[1][k];
    CHECK(std::abs(first) >= 1.9 * std::abs(second));  // first order or better: p = log2(ratio) >= 0.93
    for (int level = 0; level < 3; ++level) CHECK(std::abs(q[level][k] - fine[level][k]) <= 0.25 * std::abs(second));
  }
}
