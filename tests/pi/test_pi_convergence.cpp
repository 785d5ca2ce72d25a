// [pi][long] Step convergence of the stick mass and the slip duration with stick-line crossings counted inside a
// step (docs/path-integration.md sections 2.1 and 6.1): the Monte Carlo solver at the base case's step and path
// integration at one step per marked interval, both with the correction, against the Monte Carlo solver at a
// step 20 x smaller with the correction (the reference), 40,000 samples each. About 40 s (the reference is 4,700
// steps of 40,000 samples), so "long:" (skipped by the sanitizer pass).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using drillsim::test::make_plugin;

struct ConvergenceRun {
  FakeStudy study;
  drillsim::Status status;
};

void run_converging(ConvergenceRun& r, const std::string& solver_name, std::map<std::string, drillsim::Value> solver) {
  Components c = base_case();
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = c.friction;
  r.study.random.emplace_back("kinetic_friction", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
  solver["stick_line_crossings"] = true;
  r.status = make_plugin<drillsim::Solver>(solver_name, solver)->run(r.study);
}

/// Sample quantile (type 7) of a copy.
double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace

TEST_CASE("long: with crossings counted, MC at the base step and PI agree with MC at a 20 x smaller step",
          "[pi][long]") {
  constexpr std::int64_t samples = 40000;
  ConvergenceRun coarse, fine, pi;
  // 1.6 s from t0 covers every first entry (slip durations 1.11-1.44 s after t1 = t0 + 0.1 s).
  run_converging(coarse, "stick_slip_monte_carlo", {{"samples", samples}, {"duration", 1.6}, {"time_step", 0.006}});
  run_converging(fine, "stick_slip_monte_carlo", {{"samples", samples}, {"duration", 1.6}, {"time_step", 0.0003}});
  run_converging(pi, "path_integration", {});
  REQUIRE(coarse.status);
  REQUIRE(fine.status);
  REQUIRE(pi.status);
  const MemoryResults &c = coarse.study.sink, &f = fine.study.sink, &p = pi.study.sink;
  const double n = static_cast<double>(samples);
  // Stick mass at t13 (t2..t12 are 0 or below 2e-5 in all three): a proportion near 0.5, standard error
  // sqrt(p (1 - p) / N) = 0.0025 per run.
  const double reference = f.at("mc.stick_mass.point_13");
  const double se = std::sqrt(reference * (1.0 - reference) / n);
  const double mc = c.at("mc.stick_mass.point_13"), path = p.at("pi.stick_mass.point_13");
  CAPTURE(reference, mc, path, se);
  CHECK(std::abs(mc - reference) < 2.0 * std::sqrt(2.0) * se);  // two runs: the difference has sqrt(2) se
  // The path integration is deterministic: only the reference's error counts. With the curved bridge
  // (Options::bridge_curvature) and the drift-aware reflection (docs/path-integration.md 6.4) it gives 0.5176 at
  // one step per marked interval: 0.003 (1.2 se) below this reference's 0.5206 (with the mirror image 0.5144,
  // 2.5 se; with the frozen-drift bridge 0.5127, without any crossing correction 0.4965, 9.6 se, section 6.1).
  CHECK(std::abs(reference - path) < 2.0 * se);
  for (std::size_t k = 2; k <= 12; ++k) {  // t0, t1: all on the line
    const std::string name = std::string("point_") + (k < 10 ? "0" : "") + std::to_string(k);
    CHECK(c.at("mc.stick_mass." + name) < 1e-3);
    CHECK(p.at("pi.stick_mass." + name) < 1e-3);
  }
  // Slip duration (first passage) quantiles: the Monte Carlo solver's are first order in its step (an entry
  // found at a step's end is up to one step late); at 0.006 s they are measured 1.2e-3 s above the 0.0003 s
  // reference. The standard error of a quantile is about 2e-4 s here; a bias bound of 0.25 dt + 3 se.
  const auto& slow = c.set_named("slip_duration_s").values;
  const auto& quick = f.set_named("slip_duration_s").values;
  REQUIRE(slow.size() > 39000);
  REQUIRE(quick.size() > 39000);
  for (const double q : {0.1, 0.5, 0.9}) {
    INFO("quantile " << q);
    const double a = quantile(slow, q), b = quantile(quick, q);
    CHECK(a - b > -6e-4);
    CHECK(a - b < 0.25 * 0.006 + 6e-4);
  }
}
