// [models] The transient general path integration (engines/model/model_path_integration.hpp, the
// `model_path_integration` solver), each result against an independent reference:
//   (a) the linear oscillator from a Gaussian start: the 2-D engine's variance and mean against the exact Lyapunov
//       solution, P' = A P + P A^T + Q, m' = A m, integrated here by RK4 at a step 2000 times finer (error 1e-13);
//   (b) rigid_rotor (J w' = T0 - c w - F_N r mu sgn w + xi) decelerating into a holding friction contact: the
//       stick probability and the mean speed at marked instants against monte_carlo's engine (stochastic Heun with
//       the stick events of engines/model/contact_events.hpp), within k = 3 standard errors.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <drillsim/random.hpp>
#include <drillsim/sdk.hpp>
#include <vector>

#include "engines/model/contact_events.hpp"
#include "engines/model/model_path_integration.hpp"
#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;
namespace pie = drillsim::path_integration;
constexpr double marked_pi = 3.141592653589793238462643383279502884;

}  // namespace

TEST_CASE("transient path integration: the linear oscillator's moments against the exact Lyapunov solution",
          "[models]") {
  const double k = 1.0, c = 0.5, S0 = 0.08, G = 2.0 * marked_pi * S0;
  auto oscillator = make_plugin<drillsim::ElementModel>("nonlinear_oscillator", {{"stiffness", k}, {"damping", c}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*oscillator, nullptr, system));
  pie::GridSpec grid;
  grid.x_min = -4.5, grid.x_max = 4.5, grid.x_cells = 60;
  grid.v_min = -4.5, grid.v_max = 4.5, grid.v_cells = 60;
  mc::TransientStart start;
  start.mean_x = 1.0, start.sd_x = 0.3, start.mean_v = 0.0, start.sd_v = 0.3;
  const double tau = 0.2;
  const std::vector<std::uint64_t> steps = {0, 2, 5, 10, 20};
  std::vector<mc::TransientSnapshot> snaps;
  REQUIRE(mc::path_integrate_second_order_transient(system, S0, 0.0, grid, tau, start, steps, snaps));
  REQUIRE(snaps.size() == steps.size());

  // The exact moments: m' = A m, P' = A P + P A^T + Q, A = [[0, 1], [-k, -c]], Q = diag(0, G), from
  // m(0) = (1, 0), P(0) = diag(0.09, 0.09), by RK4 at h = 1e-4 (error ~ h^4 = 1e-16 per unit time).
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -k, -c;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(1, 1) = G;
  Eigen::Vector2d m(1.0, 0.0);
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity() * 0.09;
  auto rate = [&](const Eigen::Matrix2d& p) -> Eigen::Matrix2d { return A * p + p * A.transpose() + Q; };
  const double h = 1e-4;
  std::uint64_t done = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    for (; done < steps[i] * 2000; ++done) {
      const Eigen::Matrix2d k1 = rate(P), k2 = rate(P + 0.5 * h * k1), k3 = rate(P + 0.5 * h * k2),
                            k4 = rate(P + h * k3);
      P += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      const Eigen::Vector2d j1 = A * m, j2 = A * (m + 0.5 * h * j1), j3 = A * (m + 0.5 * h * j2), j4 = A * (m + h * j3);
      m += h / 6.0 * (j1 + 2.0 * j2 + 2.0 * j3 + j4);
    }
    const mc::TransientSnapshot& s = snaps[i];
    INFO("t = " << s.time << " s");
    CHECK(s.time == Approx(static_cast<double>(steps[i]) * tau));
    const double var_x = s.second_moment_x - s.mean_x * s.mean_x, var_v = s.second_moment_v - s.mean_v * s.mean_v;
    // A linear model's kernel is the exact Gaussian transition (Van Loan), so what is left is the quadrature of
    // the 60 x 60 grid and the kernel's truncation at 4 sd (moment matched): measured |relative error| of the
    // variances <= 4.3e-5, of the means <= 2.6e-6 (absolute, against a mean of order 1), outflow 7e-10 by t = 4 s;
    // bounds at 3-4x that (a start 0.2 sd wide on a 40-cell grid gives 1e-3: the start's quadrature dominates).
    CHECK(std::abs(var_x / P(0, 0) - 1.0) < 1.5e-4);
    CHECK(std::abs(var_v / P(1, 1) - 1.0) < 1.5e-4);
    CHECK(std::abs(s.mean_x - m(0)) < 1e-5);
    CHECK(std::abs(s.mean_v - m(1)) < 1e-5);
    CHECK(s.outflow < 2e-8);
  }
}

namespace {

/// monte_carlo's engine from `step` to `target` steps of dt: stochastic Heun with the stick events, the white-noise
/// force amplitude U per step (amplitude = sqrt(2 pi S0 / dt)) from the counter-based stream `stream`.
void advance_monte_carlo(const mc::ModelSystem& system, const mc::StickRule& rule, std::size_t samples, double dt,
                         double amplitude, std::uint64_t stream, std::uint64_t target, std::uint64_t& step, double* q,
                         double* v, std::vector<double>& xi, mc::StickBlock& sticks, mc::Workspace& work) {
  for (; step < target; ++step) {
    drillsim::standard_normals_across_samples({20261225, stream, 0, step}, samples, xi.data());
    for (double& value : xi) value *= amplitude;
    REQUIRE(mc::step_with_stick(system, rule, mc::builtin_stepper(mc::Scheme::heun), samples,
                                static_cast<double>(step) * dt, dt, q, v, xi.data(), {}, sticks, work, step));
  }
}

/// One rigid-rotor case: the applied torque, the start and the PI grid.
struct RotorCase {
  double applied_torque = 0.3;              // N m
  double start_mean = 1.0, start_sd = 0.1;  // rad/s
  double low = -0.25, high = 1.75;          // rad/s
  std::size_t cells = 200;
  double tau = 0.02;                                            // s
  std::vector<std::uint64_t> steps = {50, 100, 125, 150, 200};  // of tau
};

/// The rigid rotor's transient PI against monte_carlo's engine with `samples` samples at step dt.
void rotor_against_monte_carlo(std::size_t samples, double dt, const RotorCase& rotor_case = {}) {
  // J = 1, c = 0.5, F_N r = 1 N m, Coulomb mu_s = 0.6, mu_k = 0.5, e = 0.01 rad/s. With T0 = 0.3 N m: in slip
  // forwards w' = -0.2 - 0.5 w (+ noise), so the rotor reaches the band near t = 2 ln 3.5 = 2.5 s and sticks (T0 is
  // below the capacity 0.6) for ever: the stick probability rises from 0 to 1 over the marked instants.
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "coulomb", {{"static_coefficient", 0.6}, {"kinetic_coefficient", 0.5}, {"stick_tolerance", 0.01}});
  auto rotor = make_plugin<drillsim::ElementModel>(
      "rigid_rotor", {{"damping", 0.5}, {"applied_torque", rotor_case.applied_torque}, {"normal_force", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*rotor, friction.get(), system));
  const double S0 = 0.008, G = 2.0 * marked_pi * S0;  // G = 0.0503 rad^2/s^3
  mc::TransientStart start;
  start.mean_v = rotor_case.start_mean, start.sd_v = rotor_case.start_sd;
  // tau = 0.02 s on 200 cells (kernel sd 9.3 node gaps): the shipped config's tau = 0.01 s on 400 cells, 0.005 s
  // and 800 cells give the same stick probabilities and means to 1e-5 (docs/path-integration.md section 9).
  const double tau = rotor_case.tau;
  const std::vector<std::uint64_t>& steps = rotor_case.steps;
  pie::ScalarGridSpec grid;
  grid.low = rotor_case.low, grid.high = rotor_case.high, grid.cells = rotor_case.cells, grid.break_point = NAN;
  std::vector<mc::TransientSnapshot> snaps;
  REQUIRE(mc::path_integrate_first_order_transient(system, S0, 0.0, grid, tau, start, steps, snaps));

  // monte_carlo's engine: stochastic Heun with the stick rule, the white-noise force sqrt(2 pi S0 / dt) U per step
  // from the counter-based streams. Its stick test at the ends of the steps misses the paths that touch the band
  // inside a step (the PI's bridge counts them): the band edge moves by 0.5826 sqrt(G dt) = 0.0013 rad/s at
  // dt = 1e-4 (Broadie, Glasserman & Kou 1997), 0.0018 at 2e-4, which changes the stick probability by about
  // 0.004-0.006 at most here (the density of the arrival speed near the band is below 2 per rad/s): under 1 SE.
  mc::StickRule rule;
  REQUIRE(mc::make_stick_rule(system, rule));
  std::vector<double> v(samples), xi(samples);
  for (std::size_t i = 0; i < samples; ++i)
    v[i] = rotor_case.start_mean + rotor_case.start_sd * drillsim::standard_normal({20261225, 1, i, 0});
  mc::StickBlock sticks;
  mc::start_stick(system, rule, samples, v.data(), 8, sticks);
  mc::Workspace work;
  const double amplitude = std::sqrt(2.0 * marked_pi * S0 / dt);
  std::uint64_t step = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto target = static_cast<std::uint64_t>(std::llround(static_cast<double>(steps[k]) * tau / dt));
    advance_monte_carlo(system, rule, samples, dt, amplitude, 2, target, step, nullptr, v.data(), xi, sticks, work);
    double stuck = 0.0, sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < samples; ++i) {
      stuck += sticks.contacts[0].sticking(i) ? 1.0 : 0.0;
      sum += v[i], sum2 += v[i] * v[i];
    }
    const double n = static_cast<double>(samples), p = stuck / n, mean = sum / n;
    const double p_se = std::sqrt(std::max(p * (1.0 - p), 1.0 / n) / n);  // 1 / n: a floor for p near 0 or 1
    const double mean_se = std::sqrt((sum2 / n - mean * mean) / (n - 1.0));
    const mc::TransientSnapshot& s = snaps[k];
    INFO("t = " << s.time << " s: PI stick " << s.stick_mass << " mean " << s.mean_v << "; MC stick " << p << " +- "
                << p_se << " mean " << mean << " +- " << mean_se);
    CHECK(s.time == Approx(static_cast<double>(target) * dt));
    CHECK(std::abs(s.stick_mass - p) < 3.0 * p_se);
    CHECK(std::abs(s.mean_v - mean) < 3.0 * mean_se);
    CHECK(s.outflow < 1e-9);
  }
  (void)G;
}

}  // namespace

// Measured (8000 samples, dt = 2e-4 s), PI vs MC at t = 1, 2, 2.5, 3, 4 s: stick 0.0162 / 0.0149 +- 0.0014,
// 0.4385 / 0.4329 +- 0.0055, 0.6831 / 0.6769 +- 0.0052, 0.8385 / 0.8321 +- 0.0042, 0.9634 / 0.9631 +- 0.0021
// (z = +0.2 ... +1.5); mean speed 0.4493 / 0.4465 +- 0.0021, ..., 0.00746 / 0.00800 +- 0.00051 (|z| <= 1.4).
TEST_CASE("long: transient path integration: the rigid rotor's stick probability against monte_carlo's Heun",
          "[models][long]") {
  rotor_against_monte_carlo(8000, 2e-4);
}

// The short twin for the sanitizer stage: 1000 samples at dt = 4e-4 s (1/16 of the work).
TEST_CASE("transient path integration: the rigid rotor's stick probability against monte_carlo's Heun (short twin)",
          "[models]") {
  rotor_against_monte_carlo(1000, 4e-4);
}

// The contact that cannot hold (T0 = 0.7 N m above the capacity 0.6 N m): the rotor starts stuck at w = 0 and is
// released at once (eq 4.23), then passes through the band both ways (w' = 0.2 - 0.5 w forwards, 1.2 - 0.5 w
// backwards: E[w] -> 0.4 rad/s, sd 0.22). The PI's stuck start leaves in the first step and nothing sticks again.
// All the mass starts on the drift's jump, where the short-time Gaussian is wrong at O(tau): E[w] at 0.1 s is
// 0.03936, 0.04400, 0.04532 at tau = 0.02, 0.005, 0.00125 s (extrapolated 0.0457; MC 0.0476 +- 0.0017), hence the
// short step here (kernel sd 2.3 node gaps); by 2 s the three agree to 0.003.
TEST_CASE("transient path integration: a rotor released from stick against monte_carlo's Heun", "[models]") {
  RotorCase released;
  released.applied_torque = 0.7;
  released.start_mean = 0.0, released.start_sd = 0.0;
  released.low = -0.5, released.high = 2.0, released.cells = 250;
  released.tau = 0.00125;
  released.steps = {80, 400, 800, 1600};
  rotor_against_monte_carlo(1000, 4e-4, released);
}

// The lumped stick-slip pendulum (two_inertia_pendulum, the top at Omega = 1 rad/s) from rest, through the 2-D engine
// with the stick line (mc::relative_frame): stuck until the twist reaches theta_r = 0.98 rad at t = 0.98 s (a step
// instant, so the release is a whole step), one slip stage, then the first re-sticking, against monte_carlo's Heun
// with the stick events, within k = 3 SE. The run stops before the re-stuck probability is released again: a release
// inside a step leaves the engine a kernel of the rest of the step, which falls between the nodes when that rest is
// short (docs/path-integration.md section 9).
namespace {

/// The pendulum case below; `corrected`: both methods count stick-line crossings inside a step (PI: the bridge
/// share and the drift-aware reflection with the reversed friction's pause; MC: the bridge draws) and the means are
/// held to `mean_bias` beyond 3 SE.
void pendulum_against_monte_carlo(bool corrected, std::size_t samples, double mean_bias) {
  auto friction = make_plugin<drillsim::FrictionLaw>(
      "coulomb", {{"static_coefficient", 1.0}, {"kinetic_coefficient", 0.5}, {"stick_tolerance", 0.01}});
  auto pendulum = make_plugin<drillsim::ElementModel>("two_inertia_pendulum", {{"top_inertia", 1.0},
                                                                               {"bha_inertia", 1.0},
                                                                               {"stiffness", 1.0},
                                                                               {"damping", 0.02},
                                                                               {"top_speed", 1.0},
                                                                               {"weight_on_bit", 1.0},
                                                                               {"bit_radius", 1.0}});
  mc::ModelSystem system;
  REQUIRE(mc::make_system(*pendulum, friction.get(), system));
  mc::RelativeFrame frame;
  REQUIRE(mc::relative_frame(system, frame));
  CHECK(frame.release_position == Approx(0.98));  // (F_N r mu_s - c Omega) / k
  const double S0 = 0.003, tau = 0.245;
  pie::GridSpec grid;
  grid.x_min = -1.5, grid.x_max = 3.0, grid.x_cells = 100;
  grid.v_min = 1.0 - 3.0, grid.v_max = 1.0 + 1.0, grid.v_cells = 80;  // v = Omega - bit speed, bit in [-1, 3]
  const std::vector<std::uint64_t> steps = {2, 4, 8, 16, 20, 24, 26};
  std::vector<mc::TransientSnapshot> snaps;
  mc::StickLineOptions line_options;
  line_options.crossings = corrected, line_options.reflection_drift = corrected;
  REQUIRE(mc::path_integrate_second_order_transient(system, S0, 0.0, grid, tau, {}, steps, snaps, line_options));

  mc::StickRule rule;
  REQUIRE(mc::make_stick_rule(system, rule));
  if (corrected) REQUIRE(mc::set_stick_line_crossings(system, S0, 20261225, 4, rule) == 1);
  const std::size_t n = 2;
  const double dt = 1e-3;
  std::vector<double> q(n * samples), v(n * samples), xi(samples);
  mc::start_at_rest(system, samples, q.data(), v.data());
  mc::StickBlock sticks;
  mc::start_stick(system, rule, samples, v.data(), 8, sticks);
  mc::Workspace work;
  const double amplitude = std::sqrt(2.0 * marked_pi * S0 / dt);
  std::uint64_t step = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto target = static_cast<std::uint64_t>(std::llround(static_cast<double>(steps[k]) * tau / dt));
    advance_monte_carlo(system, rule, samples, dt, amplitude, 3, target, step, q.data(), v.data(), xi, sticks, work);
    double stuck = 0.0, sum = 0.0, sum2 = 0.0, twist = 0.0, twist2 = 0.0;
    for (std::size_t i = 0; i < samples; ++i) {
      stuck += sticks.contacts[0].sticking(i) ? 1.0 : 0.0;
      const double speed = v[frame.free * samples + i],
                   theta = q[frame.driven * samples + i] - q[frame.free * samples + i];
      sum += speed, sum2 += speed * speed, twist += theta, twist2 += theta * theta;
    }
    const double count = static_cast<double>(samples), p = stuck / count, mean = sum / count,
                 mean_twist = twist / count;
    const double p_se = std::sqrt(std::max(p * (1.0 - p), 1.0 / count) / count);
    const double mean_se = std::sqrt((sum2 / count - mean * mean) / (count - 1.0));
    const double twist_se = std::sqrt(std::max(twist2 / count - mean_twist * mean_twist, 1e-12) / (count - 1.0));
    const mc::TransientSnapshot& s = snaps[k];
    INFO("t = " << s.time << " s: PI stick " << s.stick_mass << " speed " << s.mean_v << " twist " << s.mean_x
                << "; MC stick " << p << " +- " << p_se << " speed " << mean << " +- " << mean_se << " twist "
                << mean_twist << " +- " << twist_se);
    CHECK(std::abs(s.stick_mass - p) < 3.0 * p_se);
    // The means carry the PI's bias at the release: right after it, paths dip back across u = 0 within ~0.1 s and
    // the reversed friction (eq 4.8) kicks them forward, which the one step of 0.245 s from the release point
    // represents by reflecting the kernel about the line (the chapter solver's release_substeps resolve it on a
    // window grid). Measured: |PI - MC| <= 0.011 rad in the twist, 0.013 rad/s in the bit speed, the same at
    // MC's dt = 2.5e-4 s (so not MC's step); the linear solution without the reversal is the PI's to 4e-4.
    // Bound: 3 SE plus that measured bias rounded up to 0.015.
    CHECK(std::abs(s.mean_v - mean) < 3.0 * mean_se + mean_bias);
    CHECK(std::abs(s.mean_x - mean_twist) < 3.0 * twist_se + mean_bias);
    CHECK(s.outflow < 1e-5);
  }
}

}  // namespace

TEST_CASE("long: transient path integration: the stick-slip pendulum's stick line against monte_carlo's Heun",
          "[models][long]") {
  pendulum_against_monte_carlo(false, 2000, 0.015);
}

// The same with the stick-line corrections on in both methods (docs/path-integration.md sections 2.1, 6.4 and 9),
// 4000 samples: the PI's stick probability at 6.37 s moves 0.4385 -> 0.4680 with them, the MC's (crossings and the
// reflection at u = 0) 0.453 -> 0.457 (+- 0.008): 1.4 SE apart. The means' largest difference is the twist at 1.96 s,
// one slip period after the release: PI 1.5855, MC 1.5780 +- 0.0010 (0.0075 rad, 7 SE; 0.0030 before the MC's
// reflection at u = 0, whose stochastic-Heun predictor overshoots by ~1 % per reflected step, docs/plugins.md), so
// the release bias the uncorrected comparison allows (0.015) is bounded here by 0.005 beyond 3 SE.
TEST_CASE("long: transient path integration: the pendulum's stick line with crossings in both methods",
          "[models][long]") {
  pendulum_against_monte_carlo(true, 4000, 0.005);
}
