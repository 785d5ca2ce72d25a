// Stochastic Newmark (SL) against the nonlinear Newmark Monte Carlo on the three seed cases (section 5.6.2: medium,
// light, heavy hook load): the means and stds of the bit's depth of cut and rotary speed agree within the issue's
// 2 % (means) and 10 % (stds), or 4 Monte Carlo standard errors where the sample size cannot resolve those.
// Two spans: t = 0.3 s with 200 samples, and the t = 10 s with 400 samples ("long:" tests, about 20 s
// each in a Release build; the sanitizer build of .ci/run leaves them out, it runs the short ones). The seed's
// 2000 samples are the CLI run of configs/ch5_axial_torsional.toml (docs/axial-torsional.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/statistics.hpp>

#include "at/at_test_support.hpp"
#include "plugins/solvers/axial_torsional_monte_carlo/engine/monte_carlo_study.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;

/// SN and MC of one seed case at t = duration.
void compare(double factor, double duration, std::uint64_t samples) {
  SeedStudy s = make_seed_study(model_parameters(factor), 1e5,
                                {{"duration", duration}, {"report_time", duration}, {"output_interval", duration}});
  REQUIRE(s.status.is_ok());
  drillsim::at::StochasticNewmarkResult sn;
  REQUIRE(drillsim::at::run_stochastic_newmark(*s.context, s.study, {}, sn));
  drillsim::at::MonteCarloResult mc;
  REQUIRE(drillsim::at::run_monte_carlo(*s.context, s.study, samples, 32, mc));
  const std::size_t records = s.study.grid.record_steps.size(), last = records - 1;
  std::vector<double> d(samples), w(samples);
  for (std::size_t i = 0; i < samples; ++i) {
    d[i] = mc.values[i * 2 * records + last];
    w[i] = mc.values[i * 2 * records + records + last];
  }
  const auto md = stats::moments(d.data(), samples), mw = stats::moments(w.data(), samples);
  const auto& g = sn.records.back().state;
  auto agrees = [](double sn_value, double mc_value, double stderr_mc, double relative) {
    return std::abs(sn_value - mc_value) <= std::max(4.0 * stderr_mc, relative * std::abs(mc_value));
  };
  CHECK(agrees(g.depth_of_cut_mean, md.mean, md.mean_stderr, 0.02));
  CHECK(agrees(g.depth_of_cut_std, md.std, md.std_stderr, 0.10));
  CHECK(agrees(g.angular_velocity_mean, mw.mean, mw.mean_stderr, 0.02));
  CHECK(agrees(g.angular_velocity_std, mw.std, mw.std_stderr, 0.10));
  // The 4-SE bound stays tight enough to matter (4 SE below a third of the std): 200 samples resolve a Gaussian
  // std to 5 %, the light load's bouncing depth of cut (kurtosis ~5) to ~7 %.
  CHECK(md.std_stderr < 0.085 * md.std);
  CHECK(mw.std_stderr < 0.085 * mw.std);
  // Each case sits where the seed puts it relative to 0 and d* (Figs 5.6a, 5.8a, 5.10a).
  if (factor == 0.807) CHECK((md.mean > 0 && md.mean + 2 * md.std < critical_depth));
  if (factor == 0.983) CHECK(md.mean - 3 * md.std < 0.0);  // the lower tail bounces
  if (factor == 0.768) CHECK(md.mean - 3 * md.std > critical_depth);
}

TEST_CASE("SN vs MC, medium load F_h = 0.807: means and stds agree (t = 0.3 s, 200 samples)", "[at]") {
  compare(0.807, 0.3, 200);
}
TEST_CASE("SN vs MC, light load F_h = 0.983: means and stds agree (t = 0.3 s, 200 samples)", "[at]") {
  compare(0.983, 0.3, 200);
}
TEST_CASE("SN vs MC, heavy load F_h = 0.768: means and stds agree (t = 0.3 s, 200 samples)", "[at]") {
  compare(0.768, 0.3, 200);
}
TEST_CASE("long: SN vs MC, medium load F_h = 0.807: means and stds agree (t = 10 s, 400 samples)", "[at][long]") {
  compare(0.807, 10.0, 400);
}
TEST_CASE("long: SN vs MC, light load F_h = 0.983: means and stds agree (t = 10 s, 400 samples)", "[at][long]") {
  compare(0.983, 10.0, 400);
}
TEST_CASE("long: SN vs MC, heavy load F_h = 0.768: means and stds agree (t = 10 s, 400 samples)", "[at][long]") {
  compare(0.768, 10.0, 400);
}

}  // namespace
