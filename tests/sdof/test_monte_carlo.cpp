// [sdof] The stick_slip_monte_carlo solver end to end (components, random inputs, outputs) through a test
// StudyContext: the deterministic run reproduces the reference cycle; with white noise in slip the density at a
// marked point has the mean and the exact transient covariance of the linear slip equation (eqs 4.30-4.32,
// computed here from the Lyapunov equation) within Monte Carlo confidence bounds; probability is conserved;
// results do not depend on how samples are blocked; bad inputs fail with the key named.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

#include "fake_study.hpp"
#include "sdof_test_support.hpp"

namespace {

using namespace drillsim::test::sdof;
using Catch::Matchers::Contains;
using drillsim::test::make_plugin;

struct Run {
  FakeStudy study;
  drillsim::Status status;
};

/// Runs the solver on the base case with the given solver parameters and random inputs.
void run(Run& r, std::map<std::string, drillsim::Value> solver, double noise_s0 = 0.0, double mu1_std = 0.0,
         std::map<std::string, drillsim::Value> model = {}) {
  Components c = base_case(std::move(model));
  r.study.single["model"] = c.model;
  r.study.single["bit_rock"] = c.bit;
  r.study.single["friction"] = c.friction;
  if (noise_s0 > 0.0)
    r.study.random.emplace_back("kinetic_friction",
                                make_plugin<drillsim::RandomInput>("white_noise", {{"S0", noise_s0}}));
  if (mu1_std > 0.0)
    r.study.random.emplace_back("static_friction",
                                make_plugin<drillsim::RandomInput>("gaussian", {{"mean", 0.3}, {"std", mu1_std}}));
  auto solver_plugin = make_plugin<drillsim::Solver>("stick_slip_monte_carlo", solver);
  r.status = solver_plugin->run(r.study);
}

/// Exact covariance of x'' + c x' + x = W, E[W W] = G delta, from a deterministic start: the Lyapunov equation
/// P' = A P + P A^T + Q integrated by RK4 (A = [0 1; -1 -c], Q = diag(0, G)).
void transient_covariance(double c, double G, double t, double& var_x, double& var_v, double& cov) {
  double p[3] = {0.0, 0.0, 0.0};  // xx, xv, vv
  const auto f = [&](const double* q, double* d) {
    d[0] = 2.0 * q[1];
    d[1] = q[2] - q[0] - c * q[1];
    d[2] = -2.0 * q[1] - 2.0 * c * q[2] + G;
  };
  const int steps = 4000;
  const double h = t / steps;
  for (int s = 0; s < steps; ++s) {
    double k1[3], k2[3], k3[3], k4[3], q[3];
    f(p, k1);
    for (int i = 0; i < 3; ++i) q[i] = p[i] + h / 2 * k1[i];
    f(q, k2);
    for (int i = 0; i < 3; ++i) q[i] = p[i] + h / 2 * k2[i];
    f(q, k3);
    for (int i = 0; i < 3; ++i) q[i] = p[i] + h * k3[i];
    f(q, k4);
    for (int i = 0; i < 3; ++i) p[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  var_x = p[0];
  cov = p[1];
  var_v = p[2];
}

}  // namespace

TEST_CASE("Monte Carlo without random inputs runs one sample on the reference cycle", "[sdof]") {
  Run r;
  run(r, {{"samples", std::int64_t{500}}, {"cycles", std::int64_t{4}}});
  REQUIRE(r.status);
  const auto& s = r.study.sink;
  CHECK(s.at("mc.samples") == 1.0);
  CHECK(s.at("f1") == Approx(2.7367).margin(5e-5));
  CHECK(s.at("deterministic.has_stick") == 1.0);
  CHECK(s.at("deterministic.multiplicity") == 1.0);
  CHECK(s.at("deterministic.stick_ratio") == Approx(0.27501).margin(2e-4));
  // The one sample follows the reference cycle: first period, slip and stick durations.
  CHECK(s.at("mc.period_s.mean") == Approx(s.at("deterministic.period_s")).epsilon(1e-5));
  CHECK(s.at("mc.slip_duration_s.mean") == Approx(s.at("deterministic.slip_duration_s")).epsilon(1e-5));
  CHECK(s.at("mc.stick_ratio.mean") == Approx(s.at("deterministic.stick_ratio")).margin(1e-4));
  // Marked points: t0 and t1 on the stick line (t1 is the leave instant), t2..t12 in slip.
  CHECK(s.at("mc.stick_mass.point_00") == 1.0);
  CHECK(s.at("mc.stick_mass.point_01") == 1.0);
  for (int k = 2; k <= 12; ++k)
    CHECK(s.at("mc.stick_mass.point_" + std::string(k < 10 ? "0" : "") + std::to_string(k)) == 0.0);
  const auto& marks = r.study.sink.table_named("deterministic/marked_points");
  CHECK(column(marks, "x")[1] == Approx(s.at("deterministic.leave_x")).margin(1e-6));
  CHECK(column(marks, "v")[5] < 0.4);
}

TEST_CASE("white noise in slip: mean and exact transient covariance at a marked point; probability conserved",
          "[sdof]") {
  Run r;
  const double S0 = 2e-4, samples = 4000;
  // dt~ = 0.005 keeps the scheme's covariance bias (O(dt), ~0.3 %) well under the statistical bound.
  run(r, {{"samples", std::int64_t{4000}}, {"time_step", 0.005 / text_omega_n()}, {"duration", 1.2}}, S0);
  REQUIRE(r.status);
  const auto& s = r.study.sink;
  const auto& det = s.table_named("deterministic/marked_points");
  const auto& mc = s.table_named("mc/marked_points");
  const std::size_t k = 5;  // t5 = t1 + 4 Delta: well inside slip, |u| >> e for every sample
  const double tau = column(det, "t")[k] - column(det, "t")[1];
  double var_x = 0.0, var_v = 0.0, cov = 0.0;
  transient_covariance(s.at("c"), 2.0 * 3.141592653589793 * S0, tau, var_x, var_v, cov);
  INFO("tau = " << tau << ", exact std x = " << std::sqrt(var_x) << ", std v = " << std::sqrt(var_v));
  CHECK(column(mc, "stick_mass")[k] == 0.0);
  // Mean: the slip equation is linear, so the mean is the deterministic path (4 standard errors).
  CHECK(std::abs(column(mc, "mean_x")[k] - column(det, "x")[k]) < 4.0 * std::sqrt(var_x / samples));
  CHECK(std::abs(column(mc, "mean_v")[k] - column(det, "v")[k]) < 4.0 * std::sqrt(var_v / samples));
  // Standard deviations: standard error sigma / sqrt(2 n) for Gaussian data, 4 of them.
  CHECK(std::abs(column(mc, "std_x")[k] - std::sqrt(var_x)) < 4.0 * std::sqrt(var_x / (2 * samples)));
  CHECK(std::abs(column(mc, "std_v")[k] - std::sqrt(var_v)) < 4.0 * std::sqrt(var_v / (2 * samples)));
  // Total probability: joint density + stick mass + outside = 1 at every marked point.
  const auto& xs = s.array_named("mc/x").data;
  const double dx = xs[1] - xs[0], dv = s.array_named("mc/v").data[1] - s.array_named("mc/v").data[0];
  for (std::size_t p = 0; p < 14; ++p) {
    const std::string name = std::string("point_") + (p < 10 ? "0" : "") + std::to_string(p);
    double total = 0.0;
    for (double d : s.array_named("mc/density/" + name).data) total += d * dx * dv;
    double line = 0.0;
    for (double d : s.array_named("mc/stick_line/" + name).data) line += d * dx;
    INFO(name);
    CHECK(total + s.at("mc.stick_mass." + name) + s.at("mc.outside." + name) == Approx(1.0).epsilon(1e-12));
    CHECK(line == Approx(s.at("mc.stick_mass." + name)).margin(1e-12));  // every stuck sample is on the grid
  }
}

TEST_CASE("white noise in slip: the covariance equals the scheme's exact discrete covariance (eq 4.39)", "[sdof]") {
  // At a coarse step the central-difference scheme has its own O(dt) covariance error; its exact discrete
  // covariance (propagated here from the scheme's linear update) leaves only the sampling error, so a wrong
  // noise scaling of even a few percent fails at 4 standard errors.
  Run r;
  const double S0 = 2e-4, samples = 20000;
  run(r, {{"samples", std::int64_t{20000}}, {"time_step", 0.05 / text_omega_n()}, {"duration", 0.5}}, S0);
  REQUIRE(r.status);
  const auto& s = r.study.sink;
  const double h = s.at("time_step"), c = s.at("c"), q = 2.0 * 3.141592653589793 * S0 / h;
  const auto& t = column(s.table_named("deterministic/marked_points"), "t");
  const auto steps = static_cast<int>(std::lround((t[5] - t[1]) / h));
  REQUIRE(std::abs(steps * h - (t[5] - t[1])) < 1e-9);  // the marked points are nodes
  // State (dx, dv, W_n): v_{n+1/2} = v_n + h/2 (-c v_n - x_n + W_n), x_{n+1} = x_n + h v_{n+1/2},
  // v_{n+1} = (v_{n+1/2} - h/2 x_{n+1} + h/2 W_{n+1}) / (1 + c h/2). At the leave (t1) P = diag(0, 0, q).
  const double g = 1.0 / (1.0 + 0.5 * c * h);
  double A[3][3], B[3] = {0.0, 0.5 * h * g, 1.0};
  {
    const double vh[3] = {-0.5 * h, 1.0 - 0.5 * h * c, 0.5 * h};  // v_{n+1/2} in terms of (x, v, W)
    const double x1[3] = {1.0 + h * vh[0], h * vh[1], h * vh[2]};
    for (int j = 0; j < 3; ++j) {
      A[0][j] = x1[j];
      A[1][j] = g * (vh[j] - 0.5 * h * x1[j]);
      A[2][j] = 0.0;
    }
  }
  double P[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, q}};
  for (int n = 0; n < steps; ++n) {
    double AP[3][3] = {}, next[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) AP[i][j] += A[i][k] * P[k][j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) next[i][j] += AP[i][k] * A[j][k];
        next[i][j] += B[i] * B[j] * q;
      }
    std::copy(&next[0][0], &next[0][0] + 9, &P[0][0]);
  }
  const auto& mc = s.table_named("mc/marked_points");
  INFO("discrete std x = " << std::sqrt(P[0][0]) << ", std v = " << std::sqrt(P[1][1]));
  CHECK(std::abs(column(mc, "std_x")[5] - std::sqrt(P[0][0])) < 4.0 * std::sqrt(P[0][0] / (2 * samples)));
  CHECK(std::abs(column(mc, "std_v")[5] - std::sqrt(P[1][1])) < 4.0 * std::sqrt(P[1][1] / (2 * samples)));
}

TEST_CASE("random mu1 spreads the leave point along the stick line (eq 4.23, Fig 4.4)", "[sdof]") {
  Run r;
  run(r, {{"samples", std::int64_t{3000}}, {"cycles", std::int64_t{2}}}, 0.0, 0.01);
  REQUIRE(r.status);
  const auto& mc = r.study.sink.table_named("mc/marked_points");
  // At t1 every sample sits on the stick line at x0 = f1(mu1) - c omega~: std W r_b 0.01 / (2 pi K) = 0.051898.
  const double expected = 2e5 * 0.22 * 0.01 / (2.0 * 3.141592653589793 * text_stiffness);
  CHECK(column(mc, "stick_mass")[1] == 1.0);
  CHECK(std::abs(column(mc, "std_x")[1] - expected) < 4.0 * expected / std::sqrt(2.0 * 3000));
  CHECK(std::abs(column(mc, "mean_x")[1] - r.study.sink.at("leave_x")) < 4.0 * expected / std::sqrt(3000.0));
  CHECK(column(mc, "std_v")[1] == Approx(0.0).margin(1e-12));
  // Each sample's mu1 is published for the post-processors.
  CHECK(r.study.sink.set_named("static_coefficient").values.size() == 3000);
}

TEST_CASE("Monte Carlo results do not depend on how samples are blocked", "[sdof]") {
  Run a, b;
  b.study.block = 137;
  const std::map<std::string, drillsim::Value> solver{{"samples", std::int64_t{700}}, {"cycles", std::int64_t{3}}};
  run(a, solver, 2e-4, 0.01);
  run(b, solver, 2e-4, 0.01);
  REQUIRE(a.status);
  REQUIRE(b.status);
  for (const char* name : {"period_s", "slip_duration_s", "stick_ratio"}) {
    INFO(name);
    CHECK(a.study.sink.set_named(name).values == b.study.sink.set_named(name).values);
  }
  CHECK(a.study.sink.array_named("mc/density/point_10").data == b.study.sink.array_named("mc/density/point_10").data);
  // And the noise does something: the first periods differ between samples.
  const auto& periods = a.study.sink.set_named("period_s").values;
  CHECK(*std::max_element(periods.begin(), periods.end()) > *std::min_element(periods.begin(), periods.end()));
}

TEST_CASE("stick_slip_monte_carlo bad inputs name the key", "[sdof]") {
  SECTION("time step above the stability limit 2 / omega_n") {
    Run r;
    run(r, {{"time_step", 0.7}});
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("'time_step' = 0.7") && Contains("2 / omega_n = 0.6389"));
  }
  SECTION("an unknown random input") {
    Run r;
    r.study.random.emplace_back("kinetic", make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 1e-4}}));
    run(r, {});
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("[random.kinetic]") && Contains("random.kinetic_friction"));
  }
  SECTION("a random variable as the kinetic-friction noise") {
    Run r;
    r.study.random.emplace_back("kinetic_friction",
                                make_plugin<drillsim::RandomInput>("gaussian", {{"mean", 0.0}, {"std", 1.0}}));
    run(r, {});
    CHECK_FALSE(r.status);
    CHECK_THAT(r.status.message(), Contains("[random.kinetic_friction] must be a random process"));
  }
  SECTION("an empty grid") {
    CHECK_THROWS_WITH(make_plugin<drillsim::Solver>("stick_slip_monte_carlo", {{"x_min", 2.0}, {"x_max", 1.0}}),
                      Contains("'x_max' = 1") && Contains("'x_min' = 2"));
  }
}
