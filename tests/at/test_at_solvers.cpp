// The two chapter-5 solver plugins run through a StudyContext without the host: what they publish (issue 6,
// items 6-7), the static state as an exact equilibrium of both time schemes, and reproducibility of the Monte
// Carlo for any blocking.
#include <catch2/catch.hpp>
#include <cmath>

#include "at/at_test_support.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::at;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

struct Run {
  std::shared_ptr<Solver> solver;
  std::unique_ptr<FakeStudyContext> context;
  Status status;
};

Run run(const std::string& plugin, std::map<std::string, Value> solver, const std::map<std::string, Value>& model,
        double S0, std::uint64_t map_block = 64) {
  Run r;
  r.solver = make_plugin<Solver>(plugin, solver);
  drillsim::Schema schema = drillsim::at::common_schema();
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts{
      {"model", make_plugin<ElementModel>("axial_torsional_bar", model)},
      {"bit_rock", make_plugin<BitRockLaw>("drag_bit")},
      {"friction", seed_friction()},
      {"excitation", white_noise(S0)}};
  r.context = std::make_unique<FakeStudyContext>(solver_parameters(schema, solver), parts, 20170406, map_block);
  r.status = r.solver->run(*r.context);
  return r;
}

const std::map<std::string, Value> short_span{
    {"duration", 0.2}, {"report_time", 0.1}, {"output_interval", 0.02}, {"probe_times", std::vector<double>{0.15}}};

std::map<std::string, Value> with(std::map<std::string, Value> base, const std::map<std::string, Value>& more) {
  for (const auto& [k, v] : more) base[k] = v;
  return base;
}

TEST_CASE("statistical_linearisation with its Monte Carlo check publishes Figs 5.5-5.14's data", "[at]") {
  const Run r = run("statistical_linearisation", with(short_span, {{"monte_carlo_samples", std::int64_t{40}}}),
                    model_parameters(0.983), 1e5);
  REQUIRE(r.status.is_ok());
  const auto& s = r.context->sink.scalars;
  for (const char* key : {"static_wob_N",
                          "static_depth_of_cut_m",
                          "critical_depth_of_cut_m",
                          "sn_depth_mean_m",
                          "sn_depth_std_m",
                          "sn_speed_mean_rad_per_s",
                          "sn_speed_std_rad_per_s",
                          "mc_depth_mean_m",
                          "mc_depth_std_m",
                          "mc_speed_mean_rad_per_s",
                          "mc_speed_std_rad_per_s",
                          "sn_bounce_probability_1",
                          "mc_bounce_probability_1",
                          "sn_mc_agreement_1",
                          "sn_contact_stiffness_ratio_1",
                          "sn_cutting_stiffness_ratio_1",
                          "probe_1_time_s",
                          "probe_1_sn_stick_probability_1",
                          "probe_1_mc_stick_probability_1",
                          "model.buoyant_weight_N"})
    CHECK(s.count(key) == 1);
  CHECK(s.at("static_wob_N") == Approx(seed_buoyant_weight() * 0.017).epsilon(1e-9));
  CHECK(s.at("report_time_s") == Approx(0.1));
  CHECK(s.at("probe_1_time_s") == Approx(0.15));
  // P(bounce) = Phi(-mu / sigma) from the SN moments (Fig 5.8a's shaded area).
  const double p = 0.5 * std::erfc(s.at("sn_depth_mean_m") / (std::sqrt(2.0) * s.at("sn_depth_std_m")));
  CHECK(s.at("sn_bounce_probability_1") == Approx(p).epsilon(1e-12));
  CHECK(s.at("sn_contact_stiffness_ratio_1") < 1.0);  // bounce lowers k1e/k1 (Fig 5.8c)
  const auto& sink = r.context->sink;
  const auto* time = sink.column("bit_statistics", "time");
  REQUIRE(time != nullptr);
  CHECK(time->size() == 11);  // 0, 0.02, ..., 0.2
  CHECK(sink.column("bit_statistics", "depth_std_mc_high") != nullptr);
  CHECK(sink.column("depth_density", "density_sn") != nullptr);
  CHECK(sink.column("depth_density", "density_mc") != nullptr);
  CHECK(sink.column("depth_markers", "critical_depth")->front() == Approx(critical_depth).epsilon(1e-9));
  CHECK(sink.column("probe_1_speed_density", "density_mc") != nullptr);
  // The SN density integrates to 1 over its window (5 std either side of the Monte Carlo range).
  const auto* x = sink.column("depth_density", "depth_of_cut");
  const auto* f = sink.column("depth_density", "density_sn");
  double integral = 0.0;
  for (std::size_t i = 0; i < x->size(); ++i) integral += (*f)[i] * ((*x)[1] - (*x)[0]);
  CHECK(integral == Approx(1.0).epsilon(0.02));
  std::vector<std::string> plots;
  for (const auto& plot : sink.plots) plots.push_back(plot.name);
  for (const char* name : {"bit_depth_mean", "bit_depth_std", "bit_speed_mean", "bit_speed_std", "depth_density",
                           "stiffness_ratios", "speed_density", "probe_1_speed_density"})
    CHECK(std::find(plots.begin(), plots.end(), name) != plots.end());
  // depth of cut and bit speed at the report time, and the per-sample stick-slip severity (issue 17).
  REQUIRE(sink.sets.size() == 3);
  CHECK(sink.sets[2].name == "stick_slip_severity_1");
  CHECK(sink.sets[2].values.size() == 40);  // every sample: the speed mean is positive at this load
}

TEST_CASE("without noise both schemes stay at the static state (it is their equilibrium)", "[at]") {
  const Run r = run("statistical_linearisation", with(short_span, {{"monte_carlo_samples", std::int64_t{3}}}),
                    model_parameters(0.768), 0.0);
  REQUIRE(r.status.is_ok());
  const auto& s = r.context->sink.scalars;
  const double d0 = s.at("static_depth_of_cut_m");
  for (const char* mean : {"depth_mean_sn", "depth_mean_mc"})
    for (double value : *r.context->sink.column("bit_statistics", mean)) CHECK(value == Approx(d0).epsilon(1e-9));
  for (double value : *r.context->sink.column("bit_statistics", "speed_mean_mc"))
    CHECK(value == Approx(10.0).epsilon(1e-9));
  CHECK(s.at("sn_depth_std_m") == 0.0);
  CHECK(s.at("mc_depth_std_m") == Approx(0.0).margin(1e-15));
}

TEST_CASE("axial_torsional_monte_carlo: the same values for any blocking of the samples", "[at]") {
  const auto options = with(short_span, {{"samples", std::int64_t{12}}});
  const Run a = run("axial_torsional_monte_carlo", with(options, {{"block", std::int64_t{32}}}),
                    model_parameters(0.983), 1e5, 64);
  const Run b =
      run("axial_torsional_monte_carlo", with(options, {{"block", std::int64_t{5}}}), model_parameters(0.983), 1e5, 7);
  REQUIRE(a.status.is_ok());
  REQUIRE(b.status.is_ok());
  for (const char* column : {"depth_mean_mc", "depth_std_mc", "speed_std_mc"})
    CHECK(*a.context->sink.column("bit_statistics", column) == *b.context->sink.column("bit_statistics", column));
  CHECK(a.context->sink.sets[0].values == b.context->sink.sets[0].values);
  CHECK(a.context->sink.scalars.count("sn_depth_mean_m") == 0);
}

TEST_CASE("solver bad input names the key", "[at]") {
  CHECK_THROWS_WITH(make_plugin<Solver>("statistical_linearisation", {{"duration", 1.0}, {"output_interval", 0.00015}}),
                    Contains("output_interval"));
  CHECK_THROWS_WITH(make_plugin<Solver>("statistical_linearisation", {{"monte_carlo_samples", std::int64_t{1}}}),
                    Contains("monte_carlo_samples"));
  // Coloured noise has no S0 for the stochastic Newmark scheme.
  Run r;
  r.solver = make_plugin<Solver>("statistical_linearisation", short_span);
  std::vector<std::pair<std::string, std::shared_ptr<Plugin>>> parts{
      {"model", make_plugin<ElementModel>("axial_torsional_bar", model_parameters(0.807))},
      {"bit_rock", make_plugin<BitRockLaw>("drag_bit")},
      {"friction", seed_friction()},
      {"excitation", make_plugin<RandomInput>("gaussian", {{"mean", 0.0}, {"std", 1.0}})}};
  FakeStudyContext context(solver_parameters(drillsim::at::common_schema(), short_span), parts);
  const Status status = r.solver->run(context);
  CHECK_THAT(status.message(), Contains("[excitation]") && Contains("white noise"));
}

}  // namespace
