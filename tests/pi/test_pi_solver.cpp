// The path_integration solver plugin end to end on the chapter-4 base case (through the [sdof] test study):
// outputs and probability balance, the exact slip Gaussians at the marked points, agreement with the Monte Carlo
// solver (L1 within the Monte Carlo noise floor + 4 sd of 40,000 samples, plus stated allowances), a nonlinear friction
// law, and bad inputs naming their key.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/transition.hpp"
#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

std::string point(std::size_t k) { return std::string("point_") + (k < 10 ? "0" : "") + std::to_string(k); }

struct Run {
  FakeStudy study;
  drillsim::Status status;
};

/// Runs `solver_name` on the base case with white noise S0 (0: none) and a Gaussian mu1 of std `mu1_std`;
/// `decay` > 0 replaces Coulomb friction by the exponential law with that gamma (s/rad).
void run(Run& r, const std::string& solver_name, std::map<std::string, drillsim::Value> solver, double noise_s0,
         double mu1_std = 0.0, double decay = 0.0) {
  Components c = base_case();
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = c.friction;
  if (decay > 0.0)
    r.study.single["friction"] = make_plugin<drillsim::FrictionLaw>(
        "exponential", {{"stick_tolerance", tolerance_rad_s(0.003, text_omega_n())}, {"decay", decay}});
  if (noise_s0 > 0.0)
    r.study.random.emplace_back("kinetic_friction",
                                make_plugin<drillsim::RandomInput>("white_noise", {{"S0", noise_s0}}));
  if (mu1_std > 0.0)
    r.study.random.emplace_back("static_friction",
                                make_plugin<drillsim::RandomInput>("gaussian", {{"mean", 0.3}, {"std", mu1_std}}));
  r.status = make_plugin<drillsim::Solver>(solver_name, solver)->run(r.study);
}

}  // namespace

TEST_CASE("path_integration: outputs, probability balance and the exact slip Gaussians at t2..t12", "[pi]") {
  Run r;
  // The free slip Gaussians are the exact transition only without the drift-aware reflection at the unheld line
  // (from the leave point on the line every path touches it; docs/path-integration.md 6.4 moves the t2 mean x' by
  // -6e-4 towards the fine reference), so the kernel's Gaussians are checked with the mirror image.
  run(r, "path_integration", {{"reflection_drift", false}}, 2e-4);
  REQUIRE(r.status);
  const MemoryResults& s = r.study.sink;
  CHECK(s.at("pi.linear") == 1.0);  // Coulomb friction: the exact kernel (eqs 4.30-4.32)
  CHECK(s.at("pi.steps") == 13.0);
  CHECK(s.at("pi.max_step_error") < 1e-12);
  CHECK(s.at("pi.max_total_error") < 1e-12);
  CHECK(s.at("pi.noise_intensity") == Approx(2.0 * 3.141592653589793 * 2e-4).epsilon(1e-12));
  // docs/stick-slip.md section 4: slip duration 3.796053, leave at x0 = 2.598738.
  CHECK(s.at("pi.slip_duration") == Approx(3.796053).margin(2e-4));
  CHECK(s.at("pi.leave_x") == Approx(2.598738).margin(1e-5));

  const auto& marks = s.table_named("pi/marked_points");
  const auto& xs = s.array_named("pi/x").data;
  const double dx = xs[1] - xs[0], dv = s.array_named("pi/v").data[1] - s.array_named("pi/v").data[0];
  for (std::size_t k = 0; k < 14; ++k) {
    INFO(point(k));
    double density = 0.0, line = 0.0, marginal = 0.0;
    for (double d : s.array_named("pi/density/" + point(k)).data) density += d * dx * dv;
    for (double d : s.array_named("pi/stick_line/" + point(k)).data) line += d * dx;
    for (double d : column(s.table_named("pi/marginal_x"), point(k))) marginal += d * dx;
    CHECK(density + s.at("pi.stick_mass." + point(k)) + s.at("pi.outside." + point(k)) == Approx(1.0).epsilon(1e-12));
    CHECK(line == Approx(s.at("pi.stick_mass." + point(k))).margin(1e-12));
    CHECK(marginal == Approx(1.0).margin(1e-12));
  }
  // t0, t1 on the stick line; slip through t12; about half stuck at the deterministic entry t13.
  CHECK(column(marks, "stick_mass")[0] == Approx(1.0));
  CHECK(column(marks, "stick_mass")[1] == Approx(1.0));
  for (std::size_t k = 2; k <= 11; ++k) CHECK(column(marks, "stick_mass")[k] < 1e-9);
  CHECK(column(marks, "stick_mass")[13] == Approx(0.5).margin(0.05));

  // Inside slip the state is Gaussian: mean = the deterministic slip path, covariance of eqs 4.30-4.32 for
  // x'' + c x' + x = W (xi = c / 2, omega_n = 1). The mean path is integrated here from eq 4.22 directly.
  const double c = s.at("c"), f2 = s.at("f2"), f0 = s.at("f0"), w1 = s.at("omega_1");
  const double G = s.at("pi.noise_intensity"), t1 = column(marks, "t")[1];
  double x = s.at("pi.leave_x"), v = s.at("omega_tilde"), t = t1;
  const int per_point = 2000;
  for (std::size_t k = 2; k <= 10; ++k) {
    const double h = (column(marks, "t")[k] - column(marks, "t")[k - 1]) / per_point;
    for (int i = 0; i < per_point; ++i, t += h) {
      auto rhs = [&](double tt, double xx, double vv) { return f2 + f0 * std::sin(w1 * tt) - c * vv - xx; };
      const double k1x = v, k1v = rhs(t, x, v);
      const double k2x = v + h / 2 * k1v, k2v = rhs(t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v);
      const double k3x = v + h / 2 * k2v, k3v = rhs(t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v);
      const double k4x = v + h * k3v, k4v = rhs(t + h, x + h * k3x, v + h * k3v);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    const drillsim::path_integration::Gaussian exact =
        drillsim::path_integration::oscillator_covariance(G, c / 2.0, 1.0, column(marks, "t")[k] - t1);
    INFO(point(k));
    CHECK(column(marks, "mean_x")[k] == Approx(x).margin(2e-5));
    CHECK(column(marks, "mean_v")[k] == Approx(v).margin(2e-5));
    // The seed's grid: x nodes up to 1.2 sigma_x of one step apart, 0.4 % at t2 falling to 0.01 % (see [pi]
    // engine tests); 0.5 % on the standard deviation.
    CHECK(column(marks, "std_x")[k] == Approx(std::sqrt(exact.var_x)).epsilon(5e-3));
    CHECK(column(marks, "std_v")[k] == Approx(std::sqrt(exact.var_v)).epsilon(5e-3));
  }
}

TEST_CASE("path integration and Monte Carlo agree: L1 of the marginals within the Monte Carlo noise (k = 4)", "[pi]") {
  // The Monte Carlo histograms (n = 40,000 samples) carry a sampling L1 of their own. The count in a cell of
  // probability P_i = p_i dx is binomial, so |error| has mean sqrt(2 / pi) sqrt(P_i / n) and variance
  // (1 - 2 / pi) P_i / n: the L1 to the exact marginal has mean floor = sqrt(2 / (pi n)) sum_i sqrt(P_i) (the
  // `l1_noise_floor` of host/src/comparison.cpp, 0.004-0.012 here) and, the cells nearly independent, a standard
  // deviation sd = sqrt((1 - 2 / pi) sum_i P_i / n) = 0.003. The bound is floor + k sd with k = 4, plus two
  // stated allowances for the path integration's own error, not fitted to the result:
  //  - 0.01: its standard deviations are within 0.5 % of the exact slip Gaussians (test above), and a scale
  //    error e in a Gaussian moves the L1 by 0.97 e (0.005 at 0.5 %), doubled for the stick line;
  //  - binning: the path integration gives nodal densities, the Monte Carlo cell averages, which differ by
  //    dx^2 p'' / 24, an L1 of sum_i |p_{i+1} - 2 p_i + p_{i-1}| dx / 24 from the PI marginal (the stick node
  //    of the speed marginal, a point mass, left out). It matters while a marginal is a few nodes wide or
  //    still mostly a point mass (t2-t3: 0.02-0.15); it shrinks as the slip spreads.
  // The bound is then 0.038-0.05 from t4 (measured L1 0.008-0.024; 0.036 at t3, 0.047 at t2 against 0.053). A 5 % error
  // in the path integration's spread fails: stretching its marginals by 1.05 about their mean fails 23 of the 28 L1
  // checks, by 0.95 fails 8 (L1 0.04-0.14).
  Run pi, mc;
  const double n = 40000.0;
  run(pi, "path_integration", {}, 2e-4);
  run(mc, "stick_slip_monte_carlo", {{"samples", static_cast<std::int64_t>(n)}, {"duration", 1.4}}, 2e-4);
  REQUIRE(pi.status);
  REQUIRE(mc.status);
  const MemoryResults &p = pi.study.sink, &m = mc.study.sink;
  const double dx = p.array_named("pi/x").data[1] - p.array_named("pi/x").data[0];
  const double dv = p.array_named("pi/v").data[1] - p.array_named("pi/v").data[0];
  const double pi_c = 3.14159265358979323846, k = 4.0, allowance = 0.01;
  // The bound for a pair of marginals on cells of width `width`: floor + k sd, with P_i from their mean.
  const auto bound = [&](const std::vector<double>& a, const std::vector<double>& b, double width, std::size_t skip) {
    double root_sum = 0.0, mass = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double cell = std::max(0.0, 0.5 * (a[i] + b[i])) * width;
      root_sum += std::sqrt(cell);
      mass += cell;
    }
    double binning = 0.0;
    for (std::size_t i = 1; i + 1 < a.size(); ++i)
      if (i + 1 < skip || i > skip + 1) binning += std::abs(a[i + 1] - 2.0 * a[i] + a[i - 1]) * width / 24.0;
    const double floor = std::sqrt(2.0 / (pi_c * n)) * root_sum, sd = std::sqrt((1.0 - 2.0 / pi_c) * mass / n);
    CAPTURE(floor, sd, binning);
    return floor + k * sd + allowance + binning;
  };
  const auto& vs = p.array_named("pi/v").data;
  std::size_t stick_node = 0;
  for (std::size_t i = 1; i < vs.size(); ++i)
    if (std::abs(vs[i]) < std::abs(vs[stick_node])) stick_node = i;
  for (std::size_t k_point = 0; k_point < 14; ++k_point) {
    INFO(point(k_point));
    const auto &px = column(p.table_named("pi/marginal_x"), point(k_point)),
               &mx = column(m.table_named("mc/marginal_x"), point(k_point));
    const auto &pv = column(p.table_named("pi/marginal_v"), point(k_point)),
               &mv = column(m.table_named("mc/marginal_v"), point(k_point));
    const double l1_x = drillsim::path_integration::l1_distance(px, mx, dx);
    const double l1_v = drillsim::path_integration::l1_distance(pv, mv, dv);
    const double bound_x = bound(px, mx, dx, SIZE_MAX - 2), bound_v = bound(pv, mv, dv, stick_node);
    CAPTURE(l1_x, bound_x, l1_v, bound_v);
    CHECK(l1_x < bound_x);
    CHECK(l1_v < bound_v);
    CHECK(p.at("pi.stick_mass." + point(k_point)) == Approx(m.at("mc.stick_mass." + point(k_point))).margin(0.03));
  }
}

TEST_CASE("path_integration with random mu1 and with exponential friction (the nonlinear route)", "[pi]") {
  SECTION("random mu1: the start is Gaussian along the stick line, std W r_b std(mu1) / 2 pi K") {
    Run r;
    run(r, "path_integration", {}, 2e-4, 0.01);
    REQUIRE(r.status);
    const double expected = 2e5 * 0.22 * 0.01 / (2.0 * 3.141592653589793 * text_stiffness);
    CHECK(r.study.sink.at("pi.leave_x_std") == Approx(expected).epsilon(1e-9));
    const auto& marks = r.study.sink.table_named("pi/marked_points");
    // The start on the nodes: its std to the quadrature accuracy of a Gaussian 17 nodes wide.
    CHECK(column(marks, "std_x")[1] == Approx(expected).epsilon(1e-3));
    CHECK(column(marks, "std_v")[1] == 0.0);
    CHECK(r.study.sink.at("pi.max_step_error") < 1e-12);
  }
  SECTION("exponential friction: found nonlinear, integrated by the short-time Gaussian") {
    Run r;
    // 160 x cells: the step's x-kernel is then 0.65 of the x-node gap (at 100 cells, 0.41: refused since the
    // kernel-resolution rule, docs/path-integration.md 8.1).
    run(r, "path_integration", {{"x_cells", std::int64_t{160}}, {"v_cells", std::int64_t{60}}}, 2e-4, 0.0, 0.3);
    REQUIRE(r.status);
    CHECK(r.study.sink.at("pi.linear") == 0.0);
    CHECK(r.study.sink.at("pi.max_step_error") < 1e-12);
    const auto& marks = r.study.sink.table_named("pi/marked_points");
    CHECK(column(marks, "stick_mass")[13] > 0.05);  // still stick-slip
  }
}

TEST_CASE("path_integration bad inputs name the key", "[pi]") {
  SECTION("a grid that does not contain the starting point") {
    Run r;
    run(r, "path_integration", {{"x_max", 2.5}}, 2e-4);
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("x_max") && Contains("leave point x0 = 2.59874"));
  }
  SECTION("the stick speed outside the v range") {
    Run r;
    run(r, "path_integration", {{"v_max", 0.3}}, 2e-4);
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("v_max") && Contains("stick line x' = 0.4"));
  }
  SECTION("no noise") {
    Run r;
    run(r, "path_integration", {}, 0.0);
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("[random.kinetic_friction]"));
  }
  SECTION("a coloured noise") {
    Run r;
    r.study.random.emplace_back(
        "kinetic_friction",
        make_plugin<drillsim::RandomInput>("ornstein_uhlenbeck", {{"std", 0.01}, {"correlation_time", 1.0}}));
    run(r, "path_integration", {}, 0.0);
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("is not white"));
  }
  SECTION("time step above the stability limit of the reference cycle") {
    Run r;
    run(r, "path_integration", {{"time_step", 0.7}}, 2e-4);
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("'time_step' = 0.7"));
  }
  SECTION("an unknown random input") {
    Run r;
    r.study.random.emplace_back("kinetic", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 1e-4}}));
    run(r, "path_integration", {}, 2e-4);
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("[random.kinetic]"));
  }
  SECTION("an empty grid or a negative output time") {
    CHECK_THROWS_WITH(make_plugin<drillsim::Solver>("path_integration", {{"x_min", 2.0}, {"x_max", 1.0}}),
                      Contains("'x_max' = 1") && Contains("'x_min' = 2"));
    CHECK_THROWS_WITH(make_plugin<drillsim::Solver>("path_integration", {{"output_times", std::vector<double>{-1.0}}}),
                      Contains("'output_times'"));
  }
}

TEST_CASE("path_integration: a requested time between marked points is a partial step", "[pi]") {
  // 3.9 marked intervals after t1 (Delta = 0.316337 in t~, t = t~ / omega_n): between t4 and t5, taken by a
  // partial step of 0.9 Delta from a copy of the state at t4. Its mean lies between theirs and it integrates to 1
  // like every output. (Halfway, 3.5 intervals, is refused: that partial step's x-kernel is 0.30 node gaps wide,
  // below the kernel-resolution rule's 0.45, docs/path-integration.md 8.1; 0.9 Delta gives 0.71.)
  const double omega_n = text_omega_n(), t_between = 3.9 * 0.316337 / omega_n;
  Run r;
  run(r, "path_integration", {{"output_times", std::vector<double>{t_between}}}, 2e-4);
  INFO(r.status.message());
  REQUIRE(r.status);
  const auto& table = r.study.sink.table_named("pi/marked_points");
  REQUIRE(column(table, "t").size() == 15);
  CHECK(column(table, "t")[14] == Approx(0.1 * column(table, "t")[4] + 0.9 * column(table, "t")[5]).margin(1e-5));
  const double mean_v = column(table, "mean_v")[14];
  CHECK(mean_v < column(table, "mean_v")[4]);
  CHECK(mean_v > column(table, "mean_v")[5]);
  CHECK(r.study.sink.at("pi.stick_mass.time_00") == 0.0);
  const auto& xs = r.study.sink.array_named("pi/x").data;
  const double dx = xs[1] - xs[0],
               dv = r.study.sink.array_named("pi/v").data[1] - r.study.sink.array_named("pi/v").data[0];
  double total = 0.0;
  for (double d : r.study.sink.array_named("pi/density/time_00").data) total += d * dx * dv;
  CHECK(total == Approx(1.0).epsilon(1e-12));
  // The partial step does not disturb the main integration: 13 steps as without the extra instant.
  CHECK(r.study.sink.at("pi.steps") == 13.0);
}
