// Broomstick and friction calibration (issue 17, item 2): synthetic field data made from known cased- and
// open-hole friction factors plus Gaussian noise must be recovered within the stated confidence intervals.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <drillsim/random.hpp>
#include <drillsim/units.hpp>
#include <filesystem>
#include <fstream>

#include "drag/drag_test_support.hpp"
#include "plugins/solvers/friction_calibration/broomstick.hpp"
#include "plugins/solvers/friction_calibration/field_data.hpp"
#include "plugins/solvers/friction_calibration/least_squares.hpp"

namespace {

using namespace drillsim;
using namespace drillsim::test::drag;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;
namespace fc = drillsim::friction_calibration;
namespace fs = std::filesystem;

constexpr double cal_true_cased = 0.15, cal_true_open = 0.30, cal_noise = 8e3;  // N
constexpr double cal_shoe = 800.0;                                              // m, in the S-well's hold

struct CalibrationScratch {
  CalibrationScratch() {
    std::string pattern = (fs::temp_directory_path() / "drillsim-calibration-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~CalibrationScratch() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  fs::path path;
};

ParameterSet cal_well_parameters() {
  ParameterSet p;
  for (const auto& [k, v] : seed_solver_parameters()) p.set(k, v);
  return p;
}

const std::vector<double> cal_depths = {900, 1000, 1100, 1200, 1300, 1400, 1500, 1600, 1700};
const DragOperation cal_trips[] = {DragOperation::hoisting, DragOperation::lowering};

/// Noisy hook loads at every (depth, trip) from the true friction factors: one seed, one data set.
std::vector<double> cal_synthetic(const fc::Broomstick& b, const DragModel& model, std::uint64_t seed,
                                  std::vector<double>* exact = nullptr) {
  std::vector<double> out;
  std::uint64_t step = 0;
  for (std::size_t k = 0; k < b.depth_count(); ++k)
    for (DragOperation op : cal_trips) {
      double hook = 0.0, torque = 0.0;
      REQUIRE(b.surface(model, op, k, cal_true_cased, cal_true_open, hook, torque).is_ok());
      if (exact != nullptr) exact->push_back(hook);
      out.push_back(hook + cal_noise * standard_normal({seed, stream_id("field_noise"), 0, step++}));
    }
  return out;
}

fc::Model cal_model_of(const fc::Broomstick& b, const DragModel& model) {
  return [&b, &model](const std::vector<double>& theta, std::vector<double>& out) {
    out.clear();
    for (std::size_t k = 0; k < b.depth_count(); ++k)
      for (DragOperation op : cal_trips) {
        double hook = 0.0, torque = 0.0;
        DRILLSIM_TRY(b.surface(model, op, k, theta[0], theta[1], hook, torque));
        out.push_back(hook);
      }
    return Status::ok();
  };
}

}  // namespace

TEST_CASE("broomstick: the shoe splits the friction, and equal factors give the one-friction string", "[drag]") {
  const auto model = make_plugin<DragModel>("soft_string");
  const fc::Broomstick cased(cal_well_parameters(), cal_shoe, cal_depths);
  const fc::Broomstick uniform(cal_well_parameters(), std::nan(""), cal_depths);
  for (std::size_t k = 0; k < cal_depths.size(); ++k) {
    double a = 0.0, b = 0.0, ta = 0.0, tb = 0.0;
    REQUIRE(cased.surface(*model, DragOperation::hoisting, k, 0.22, 0.22, a, ta).is_ok());
    REQUIRE(uniform.surface(*model, DragOperation::hoisting, k, 0.0, 0.22, b, tb).is_ok());  // no shoe: all open hole
    CHECK(a == Approx(b).epsilon(1e-12));  // a straight element cut at the shoe balances exactly
  }
  // At TD with one friction factor: the seed study's pick-up hook load (torque_drag, tests/drag).
  double hook = 0.0, torque = 0.0;
  REQUIRE(uniform.surface(*model, DragOperation::hoisting, cal_depths.size() - 1, 0.22, 0.22, hook, torque).is_ok());
  CHECK(hook == profile(*model, seed_s_well(), load_of(DragOperation::hoisting), 0.22).surface());
  // Zero friction: the buoyed weight over TVD whatever the cased friction would be.
  double free_hook = 0.0;
  REQUIRE(cased.surface(*model, DragOperation::hoisting, 0, 0.0, 0.0, free_hook, torque).is_ok());
  double pick = 0.0, slack = 0.0;
  REQUIRE(cased.surface(*model, DragOperation::hoisting, 0, 0.3, 0.3, pick, torque).is_ok());
  REQUIRE(cased.surface(*model, DragOperation::lowering, 0, 0.3, 0.3, slack, torque).is_ok());
  CHECK(pick > free_hook);
  CHECK(slack < free_hook);
}

TEST_CASE("friction calibration: Gauss-Newton recovers the factors, intervals cover at their level", "[drag]") {
  const auto model = make_plugin<DragModel>("soft_string");
  const fc::Broomstick b(cal_well_parameters(), cal_shoe, cal_depths);
  const fc::Model m = cal_model_of(b, *model);
  // Noise-free data: the fit is exact.
  std::vector<double> exact;
  (void)cal_synthetic(b, *model, 1, &exact);
  fc::LeastSquaresFit fit;
  exact[0] += 1.0;  // s > 0, so the covariance exists
  REQUIRE(fc::fit_least_squares(m, exact, {0.2, 0.2}, 0.0, 0.95, 1e-5, fit).is_ok());
  CHECK(fit.estimate[0] == Approx(cal_true_cased).margin(1e-4));
  CHECK(fit.estimate[1] == Approx(cal_true_open).margin(1e-4));
  // 40 noisy data sets: each 95 % interval covers the truth with probability 0.95, so 40 intervals miss
  // it 2 times on average; P(more than 7 misses) = 1.6e-3 for Binomial(40, 0.05). The standard errors are
  // checked against the spread of the estimates: the sample std of 40 values has a relative SE of 11 %.
  const int runs = 40;
  int covered[2] = {0, 0};
  double sum[2] = {0, 0}, sum2[2] = {0, 0}, se[2] = {0, 0};
  for (int seed = 1; seed <= runs; ++seed) {
    const std::vector<double> data = cal_synthetic(b, *model, static_cast<std::uint64_t>(seed));
    REQUIRE(fc::fit_least_squares(m, data, {0.2, 0.2}, 0.0, 0.95, 1e-5, fit).is_ok());
    REQUIRE(fit.converged);
    const double truth[2] = {cal_true_cased, cal_true_open};
    for (int k = 0; k < 2; ++k) {
      covered[k] += fit.low[k] <= truth[k] && truth[k] <= fit.high[k];
      sum[k] += fit.estimate[k];
      sum2[k] += fit.estimate[k] * fit.estimate[k];
      se[k] += fit.standard_error[k] / runs;
    }
  }
  for (int k = 0; k < 2; ++k) {
    INFO("parameter " << k << ": covered " << covered[k] << " of " << runs << ", mean SE " << se[k]);
    CHECK(covered[k] >= runs - 7);
    const double mean = sum[k] / runs, std = std::sqrt((sum2[k] - runs * mean * mean) / (runs - 1));
    CHECK(std::fabs(mean - (k == 0 ? cal_true_cased : cal_true_open)) < 4.0 * se[k] / std::sqrt(runs));
    CHECK(std == Approx(se[k]).epsilon(0.35));  // 3 relative SEs of a sample std
  }
}

TEST_CASE("friction_calibration solver: field data in field units, fitted within the stated interval", "[drag]") {
  CalibrationScratch scratch;
  const auto model = make_plugin<DragModel>("soft_string");
  const fc::Broomstick b(cal_well_parameters(), cal_shoe, cal_depths);
  const std::vector<double> data = cal_synthetic(b, *model, 7);
  const fs::path csv = scratch.path / "field.csv";
  {
    std::ofstream out(csv);
    out << "# synthetic: true cased 0.15, open 0.30, noise 8 kN\n";
    out << "bit_depth [ft],operation,hook_load [klbf]\n";
    std::size_t j = 0;
    for (std::size_t k = 0; k < cal_depths.size(); ++k)
      for (const char* op : {"pick_up", "slack_off"}) {
        char line[128];
        std::snprintf(line, sizeof line, "%.17g,%s,%.17g\n", units::from_si(cal_depths[k], "ft", "m"), op,
                      units::from_si(data[j++], "klbf", "N"));
        out << line;
      }
  }
  std::map<std::string, Value> given = seed_solver_parameters();
  given["casing_shoe_depth"] = cal_shoe;
  given["field_data"] = csv.string();
  given["bit_depth_step"] = 200.0;
  const auto solver = make_plugin<Solver>("friction_calibration", given);
  FakeStudyContext context(ParameterSet{}, {{"model", model}});
  const Status status = solver->run(context);
  REQUIRE(status.is_ok());
  const auto& s = context.sink.scalars;
  // The same data fitted directly: the solver read the units right (ft, klbf) and fits the same thing.
  fc::LeastSquaresFit fit;
  REQUIRE(fc::fit_least_squares(cal_model_of(b, *model), data, {0.22, 0.22}, 0.0, 0.95, 1e-5, fit).is_ok());
  CHECK(s.at("calibration.cased_hole_friction_1") == Approx(fit.estimate[0]).epsilon(1e-6));
  CHECK(s.at("calibration.open_hole_friction_1") == Approx(fit.estimate[1]).epsilon(1e-6));
  CHECK(s.at("calibration.cased_hole_friction.low_1") <= cal_true_cased);
  CHECK(s.at("calibration.cased_hole_friction.high_1") >= cal_true_cased);
  CHECK(s.at("calibration.open_hole_friction.low_1") <= cal_true_open);
  CHECK(s.at("calibration.open_hole_friction.high_1") >= cal_true_open);
  CHECK(s.at("calibration.hookload_residual_std_N") == Approx(cal_noise).epsilon(0.5));  // 18 - 2 dof
  CHECK(s.at("calibration.points_1") == 18);
  const Table* broomstick = context.sink.table_named("broomstick");
  REQUIRE(broomstick != nullptr);
  CHECK(broomstick->columns[0].values.front() == 400.0);  // first multiple of 200 m below the 200 m collar
  CHECK(broomstick->columns[0].values.back() == 1700.0);
  REQUIRE(context.sink.table_named("field_data_hoisting") != nullptr);
  CHECK(context.sink.plots.size() == 2);
}

TEST_CASE("field data: units per column, operations by their rig names, errors with file and line", "[drag]") {
  CalibrationScratch scratch;
  auto write = [&](const std::string& text) {
    const fs::path file = scratch.path / "f.csv";
    std::ofstream(file) << text;
    return file.string();
  };
  const fc::FieldData d =
      fc::read_field_data(write("md [ft]; operation; hook load (klbf); torque [kft lbf]\n1000;RIH;100;\n"
                                "2000;pooh;150;12.5\n"));
  REQUIRE(d.points.size() == 2);
  CHECK(d.points[0].bit_depth == Approx(304.8).epsilon(1e-15));
  CHECK(d.points[0].operation == DragOperation::lowering);
  CHECK(d.points[0].hook_load == Approx(100 * 4448.2216152605).epsilon(1e-13));
  CHECK(std::isnan(d.points[0].torque));
  CHECK(d.points[1].torque == Approx(12.5e3 * 0.3048 * 4.4482216152605).epsilon(1e-13));
  CHECK_THROWS_WITH(fc::read_field_data(write("bit_depth [m],operation,hook_load [kN]\n100,drilling,5\n")),
                    Contains("f.csv:2: operation 'drilling'"));
  CHECK_THROWS_WITH(fc::read_field_data(write("bit_depth [klbf],operation,hook_load\n")),
                    Contains("f.csv:1: column 'bit_depth [klbf]': 'klbf' is a unit of N, not of m"));
  CHECK_THROWS_WITH(fc::read_field_data(write("depth,hook_load\n")), Contains("must name the columns"));
  CHECK_THROWS_WITH(fc::read_field_data(write("bit_depth,operation,hook_load\n# none\n")), Contains("no field-data"));
}

TEST_CASE("friction_calibration posterior: the random-friction model's mean and spread are recovered", "[drag]") {
  // Data made under the seed's strategy 1: every element's friction N(m, s^2) afresh for every recorded
  // hook load, m = 0.15 cased / 0.30 open, s = 0.04, plus 2 kN measurement noise; 41 depths x pick-up and slack-off.
  CalibrationScratch scratch;
  const auto model = make_plugin<DragModel>("soft_string");
  std::vector<double> grid;
  for (double d = 900.0; d <= 1700.0; d += 20.0) grid.push_back(d);
  const fc::Broomstick b(cal_well_parameters(), cal_shoe, grid);
  const double s_true = 0.04, sigma_true = 2e3;
  const fs::path csv = scratch.path / "random.csv";
  {
    std::ofstream out(csv);
    out << "bit_depth,operation,hook_load\n";
    std::uint64_t j = 0;
    for (std::size_t k = 0; k < grid.size(); ++k)
      for (DragOperation op : cal_trips) {
        std::vector<double> mu(b.element_count(k));
        for (std::size_t i = 0; i < mu.size(); ++i)
          mu[i] = (b.element_cased(k, i) ? cal_true_cased : cal_true_open) +
                  s_true * standard_normal({11, stream_id("field_friction"), j, i});
        double hook = 0.0, torque = 0.0;
        REQUIRE(b.surface(*model, op, k, mu, hook, torque).is_ok());
        hook += sigma_true * standard_normal({11, stream_id("field_noise"), j, 0});
        char line[128];
        std::snprintf(line, sizeof line, "%.17g,%s,%.17g\n", grid[k],
                      op == DragOperation::hoisting ? "pick_up" : "slack_off", hook);
        out << line;
        ++j;
      }
  }
  std::map<std::string, Value> given = seed_solver_parameters();
  given["casing_shoe_depth"] = cal_shoe;
  given["field_data"] = csv.string();
  given["bit_depth_step"] = 400.0;
  given["samples"] = std::int64_t{8000};
  given["posterior_burn_in"] = std::int64_t{1000};
  const auto solver = make_plugin<Solver>("friction_calibration", given);
  FakeStudyContext context(ParameterSet{}, {{"model", model}});
  REQUIRE(solver->run(context).is_ok());
  const double acceptance = context.sink.scalars.at("posterior.acceptance_1");
  CHECK(acceptance > 0.05);
  CHECK(acceptance < 0.7);
  auto interval_covers = [&](const std::string& name, double truth) {
    const SampleSet* set = context.sink.set("posterior." + name);
    REQUIRE(set != nullptr);
    REQUIRE(set->values.size() == 7000);
    std::vector<double> v = set->values;
    std::sort(v.begin(), v.end());
    const double low = v[static_cast<std::size_t>(0.005 * v.size())];
    const double high = v[static_cast<std::size_t>(0.995 * v.size())];
    INFO(name << ": 99 % credible interval " << low << " to " << high << ", truth " << truth);
    CHECK(low <= truth);
    CHECK(truth <= high);
    return high - low;
  };
  CHECK(interval_covers("cased_hole_friction_1", cal_true_cased) < 0.1);
  CHECK(interval_covers("open_hole_friction_1", cal_true_open) < 0.1);
  // The spread is resolved, not just bounded: its interval stays above s / 10 and is narrower than 2 s.
  CHECK(interval_covers("friction_spread_1", s_true) < 2.0 * s_true);
  const SampleSet* spread = context.sink.set("posterior.friction_spread_1");
  std::vector<double> v = spread->values;
  std::sort(v.begin(), v.end());
  CHECK(v[static_cast<std::size_t>(0.005 * v.size())] > 0.1 * s_true);
}

TEST_CASE("posterior's variance: the delta method against Monte Carlo of the random-friction hook load", "[drag]") {
  // V = sum_i (dF/dmu_i)^2 makes s^2 V the variance of the hook load when every element's friction is
  // N(m, s^2); 4000 Monte Carlo draws at TD must agree within their sampling error (2.2 % for a std).
  const auto model = make_plugin<DragModel>("soft_string");
  const fc::Broomstick b(cal_well_parameters(), cal_shoe, {1700.0});
  const std::size_t n = b.element_count(0);
  std::vector<double> mu(n);
  for (std::size_t i = 0; i < n; ++i) mu[i] = b.element_cased(0, i) ? cal_true_cased : cal_true_open;
  for (DragOperation op : cal_trips) {
    double v = 0.0, torque = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double up = 0.0, down = 0.0;
      std::vector<double> m = mu;
      m[i] += 1e-5;
      REQUIRE(b.surface(*model, op, 0, m, up, torque).is_ok());
      m[i] -= 2e-5;
      REQUIRE(b.surface(*model, op, 0, m, down, torque).is_ok());
      v += (up - down) / 2e-5 * (up - down) / 2e-5;
    }
    const double s = 0.04;
    double sum = 0.0, sum2 = 0.0;
    const int draws = 4000;
    for (int d = 0; d < draws; ++d) {
      std::vector<double> m = mu;
      for (std::size_t i = 0; i < n; ++i) m[i] += s * standard_normal({5, stream_id("delta"), std::uint64_t(d), i});
      double hook = 0.0;
      REQUIRE(b.surface(*model, op, 0, m, hook, torque).is_ok());
      sum += hook;
      sum2 += hook * hook;
    }
    const double mean = sum / draws, std = std::sqrt((sum2 - draws * mean * mean) / (draws - 1));
    INFO("operation " << static_cast<int>(op) << ": MC std " << std << ", delta method " << s * std::sqrt(v));
    CHECK(std == Approx(s * std::sqrt(v)).epsilon(3 * 0.0112));
  }
}
