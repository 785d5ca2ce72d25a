// Stochastic Newmark (SL) against the nonlinear Newmark Monte Carlo on the three seed cases (section 5.6.2: medium,
// light, heavy hook load): the means and stds of the bit's depth of cut and rotary speed agree within k = 4 Monte
// Carlo standard errors, plus, for the bit speed's std at t = 10 s only, the closure's documented bias (below).
// Two spans: t = 0.3 s with 6000 samples (about 4 s each in Release; the medium load 24,000, about 16 s), and the
// issue's t = 10 s with 400 samples (about 20 s each in Release). All six are "long:" tests: the sanitizer build of
// .ci/run leaves them out (the t = 0.3 s three took 126 s there), because its other tests run the same code: the
// nonlinear Newmark Monte Carlo and stochastic Newmark against the exact covariance of the linear system
// (test_stochastic_newmark_linear.cpp), and the ch5 configs' smoke runs. The seed's 2000 samples are the CLI run of
// configs/ch5_axial_torsional.toml (docs/axial-torsional.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/statistics.hpp>

#include "at/at_test_support.hpp"
#include "engines/axial_torsional/monte_carlo_study.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;

/// SN and MC of one seed case at t = duration.
void compare(double factor, double duration, std::uint64_t samples, double resolution) {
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
    d[i] = mc.values[i * mc.stride + last];
    w[i] = mc.values[i * mc.stride + records + last];
  }
  const auto md = stats::moments(d.data(), samples), mw = stats::moments(w.data(), samples);
  const auto& g = sn.records.back().state;
  CAPTURE(factor, samples);
  // |SN - MC| <= k SE_MC + allowance, k = 4 (SN's own error is deterministic and far smaller: stochastic
  // Newmark matches the exact Van Loan covariance to 2e-4, test_stochastic_newmark_linear.cpp). The only allowance
  // is the statistical linearisation's bias on the bit speed's std at t = 10 s: 2.5-3 % above the MC over two
  // white-noise draws of 2000 samples (docs/axial-torsional.md section 8), so 3 % of the MC std there. At
  // t = 0.3 s the speed std is not yet biased (SN within 0.6 % of the MC at 6000 samples,
  // below 0.7 SE).
  const double k = 4.0, speed_std_bias = duration > 1.0 ? 0.03 : 0.0;
  auto agrees = [&](double sn_value, double mc_value, double stderr_mc, double allowance) {
    CAPTURE(sn_value, mc_value, stderr_mc, (sn_value - mc_value) / stderr_mc);
    return std::abs(sn_value - mc_value) <= k * stderr_mc + allowance * std::abs(mc_value);
  };
  CHECK(agrees(g.depth_of_cut_mean, md.mean, md.mean_stderr, 0.0));
  CHECK(agrees(g.depth_of_cut_std, md.std, md.std_stderr, 0.0));
  CHECK(agrees(g.angular_velocity_mean, mw.mean, mw.mean_stderr, 0.0));
  CHECK(agrees(g.angular_velocity_std, mw.std, mw.std_stderr, speed_std_bias));
  // The bound's resolution: 6000 samples resolve a std to SE 0.9-1.0 % (4 SE ~ 3.7-4 %; SN and MC differ by < 1 %
  // there, so a 5 % error in a std fails: scaling SN's stds by 1.05 or 0.95 fails all six std checks, at 5-6 SE), 400
  // samples to ~3.5 % and the light load's bouncing depth of cut (kurtosis ~5) to ~7 % at 10 s.
  CHECK(md.std_stderr < resolution * md.std);
  CHECK(mw.std_stderr < resolution * mw.std);
  // Each case sits where the seed puts it relative to 0 and d* (Figs 5.6a, 5.8a, 5.10a).
  if (factor == 0.807) CHECK((md.mean > 0 && md.mean + 2 * md.std < critical_depth));
  if (factor == 0.983) CHECK(md.mean - 3 * md.std < 0.0);  // the lower tail bounces
  // Heavy load: the lower tail stays above d*. SN itself puts the mean 2.94 stds above d* at t = 10 s, so the
  // margin is 2.5 stds: 400 samples resolve (mean - d*) / std to +-0.11 (1 SE: the std's 3.5 % and the mean's
  // 0.05), so a correct MC fails only beyond 4 SE while a mean 0.5 std too low or a std 17 % too high fails.
  if (factor == 0.768) CHECK(md.mean - (duration > 1.0 ? 2.5 : 3.0) * md.std > critical_depth);
}

TEST_CASE("long: SN vs MC, medium load F_h = 0.807: means and stds agree (t = 0.3 s, 24000 samples)", "[at][long]") {
  // 24,000 samples, not 6000: with the block normals (docs/seed-deviations.md) the first 6000 samples' depth-of-cut
  // std sits 3.7 of its SEs below the 24,000-sample value (4.2 SE from SN, a fluctuation of that stream); 24,000
  // put it 0.7 % (1.6 SE) from SN, under a bound twice as tight (SE 0.46 %).
  compare(0.807, 0.3, 24000, 0.0105);
}
TEST_CASE("long: SN vs MC, light load F_h = 0.983: means and stds agree (t = 0.3 s, 6000 samples)", "[at][long]") {
  compare(0.983, 0.3, 6000, 0.0105);
}
TEST_CASE("long: SN vs MC, heavy load F_h = 0.768: means and stds agree (t = 0.3 s, 6000 samples)", "[at][long]") {
  compare(0.768, 0.3, 6000, 0.0105);
}
TEST_CASE("long: SN vs MC, medium load F_h = 0.807: means and stds agree (t = 10 s, 400 samples)", "[at][long]") {
  compare(0.807, 10.0, 400, 0.085);
}
TEST_CASE("long: SN vs MC, light load F_h = 0.983: means and stds agree (t = 10 s, 400 samples)", "[at][long]") {
  compare(0.983, 10.0, 400, 0.085);
}
TEST_CASE("long: SN vs MC, heavy load F_h = 0.768: means and stds agree (t = 10 s, 400 samples)", "[at][long]") {
  compare(0.768, 10.0, 400, 0.085);
}

}  // namespace
