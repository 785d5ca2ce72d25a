// [models] The transient Gaussian closure of a nonlinear model with a prescribed speed against Monte Carlo: the
// pendulum of configs/benchmarks/pendulum_friction_prescribed_speed_transient.toml (top driven at Omega = 0.5
// rad/s, bit on the velocity-weakening exponential law, white noise on the bit, from the bit at rest), the closure
// marched by RK4 and the samples by monte_carlo's own slip-only kernel (mc::start_at_rest, the white_noise
// plugin's counter-based draws, mc::step with the stochastic Heun scheme), at dt = 0.002 s.
//
// The closure is approximate (the Gaussian misses the kink of the friction at zero speed), so its error against the
// Monte Carlo was measured once at 400 000 samples (the [.measure] case below prints it; docs/benchmarks.md,
// section 9), and each instant asserts that the difference at N samples is that error within k = 4 standard errors
// of the Monte Carlo variance (from the samples' fourth moment), plus 2 SE of the measurement. The bit's mean
// speed is asserted likewise. At N = 40 000 the band on a variance is about +- 3 %, so a 5 % change of the
// closure's variance fails it. The Heun step bias (weak order 2, (omega dt)^2 ~ 2e-5) is far below the band.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <drillsim/sdk.hpp>

#include "engines/model/gaussian_closure.hpp"
#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;
namespace mc = drillsim::model_mc;

constexpr double pendulum_dt = 0.002, pendulum_speed = 0.5, pendulum_S0 = 0.02;
const std::vector<std::uint64_t> instant_steps = {250, 500, 1000, 2000};  // 0.5, 1, 2, 4 s

struct Pendulum {
  std::shared_ptr<drillsim::ElementModel> model;
  std::shared_ptr<drillsim::FrictionLaw> friction;
  mc::ModelSystem system;
};

Pendulum friction_pendulum() {
  Pendulum p;
  p.model = make_plugin<drillsim::ElementModel>("two_inertia_pendulum", {{"top_inertia", 1.0},
                                                                         {"bha_inertia", 1.0},
                                                                         {"stiffness", 4.0},
                                                                         {"damping", 0.2},
                                                                         {"top_damping", 0.5},
                                                                         {"bha_damping", 0.5},
                                                                         {"top_drive", std::string("speed")},
                                                                         {"top_speed", pendulum_speed},
                                                                         {"weight_on_bit", 1.0},
                                                                         {"bit_radius", 1.0}});
  p.friction = make_plugin<drillsim::FrictionLaw>(
      "exponential", {{"static_coefficient", 0.3}, {"coulomb_coefficient", 0.21}, {"decay", 1.0}});
  REQUIRE(mc::make_system(*p.model, p.friction.get(), p.system));
  return p;
}

/// The bit speed's sample mean and variance at each instant, with their standard errors.
struct Sampled {
  double mean = 0.0, mean_se = 0.0, variance = 0.0, variance_se = 0.0;
};

std::vector<Sampled> monte_carlo(const mc::ModelSystem& system, std::uint64_t samples) {
  auto noise = make_plugin<drillsim::RandomInput>("white_noise", {{"S0", pendulum_S0}, {"unit", std::string("N m")}});
  constexpr std::size_t block = 1000;
  const std::size_t n = system.dofs;
  std::vector<std::vector<double>> speeds(instant_steps.size(), std::vector<double>(samples));
  std::vector<double> q(n * block), v(n * block), xi(block);
  mc::Workspace work;
  for (std::uint64_t first = 0; first < samples; first += block) {
    const std::size_t count = static_cast<std::size_t>(std::min<std::uint64_t>(block, samples - first));
    mc::start_at_rest(system, count, q.data(), v.data());
    drillsim::RandomRequest request;
    request.seed = 20261224;
    request.stream = 1;
    request.first_sample = first;
    request.sample_count = count;
    request.dt = pendulum_dt;
    request.values = xi.data();
    std::size_t next = 0;
    for (std::uint64_t k = 0; k < instant_steps.back(); ++k) {
      request.step = k;
      const drillsim::Status drawn = noise->draw(request);
      const drillsim::Status stepped =
          mc::step(system, mc::builtin_stepper(mc::Scheme::heun), count, static_cast<double>(k) * pendulum_dt,
                   pendulum_dt, q.data(), v.data(), xi.data(), work);
      if (!drawn || !stepped) FAIL("the Monte Carlo step failed: " << drawn.message() << stepped.message());
      if (k + 1 == instant_steps[next]) {
        for (std::size_t s = 0; s < count; ++s) speeds[next][first + s] = v[1 * count + s];
        ++next;
      }
    }
  }
  std::vector<Sampled> out;
  const auto N = static_cast<double>(samples);
  for (const std::vector<double>& w : speeds) {
    double mean = 0.0;
    for (const double x : w) mean += x / N;
    double m2 = 0.0, m4 = 0.0;
    for (const double x : w) {
      const double d = (x - mean) * (x - mean);
      m2 += d / N;
      m4 += d * d / N;
    }
    Sampled s;
    s.mean = mean;
    s.mean_se = std::sqrt(m2 / N);
    s.variance = m2 * N / (N - 1.0);
    s.variance_se = std::sqrt((m4 - m2 * m2) / N);  // the sample variance's standard error (any distribution)
    out.push_back(s);
  }
  return out;
}

std::vector<mc::TransientMoments> closure(const mc::ModelSystem& system) {
  mc::TransientPlan plan;
  plan.step = pendulum_dt;
  plan.record_steps = instant_steps;
  plan.start_mean = Eigen::VectorXd::Zero(4);
  plan.start_mean(2) = pendulum_speed;  // the top at its speed, the bit at rest
  plan.start_covariance = Eigen::MatrixXd::Zero(4, 4);
  std::vector<mc::TransientMoments> out;
  REQUIRE(mc::gaussian_closure_transient(system, pendulum_S0, 0.0, {}, plan, out));
  return out;
}

// The closure's error against 400 000 samples (the [.measure] case): closure minus Monte Carlo, the mean speed in
// rad/s and the variance relative, each with the measurement's standard error.
struct Measured {
  double mean_difference, mean_se, variance_relative, variance_relative_se;
};
const Measured measured[] = {
    {0.001031, 0.000247, -0.028037, 0.002281},   // 0.5 s: the closure's variance 2.8 % low
    {0.001169, 0.000300, -0.007582, 0.002193},   // 1 s
    {-0.000990, 0.000407, -0.015603, 0.002191},  // 2 s
    {0.000466, 0.000432, -0.035368, 0.002098},   // 4 s: 3.5 % low, near the stationary closure's error
};

void compare(std::uint64_t samples) {
  const Pendulum p = friction_pendulum();
  const std::vector<mc::TransientMoments> g = closure(p.system);
  const std::vector<Sampled> m = monte_carlo(p.system, samples);
  for (std::size_t i = 0; i < m.size(); ++i) {
    INFO("t = " << g[i].time << " s, " << samples << " samples");
    const double variance = g[i].covariance(3, 3), relative = variance / m[i].variance - 1.0;
    const double relative_se = m[i].variance_se / m[i].variance;
    INFO("closure variance " << variance << ", Monte Carlo " << m[i].variance << " +- " << m[i].variance_se);
    CHECK(std::abs(relative - measured[i].variance_relative) <=
          4.0 * relative_se + 2.0 * measured[i].variance_relative_se);
    INFO("closure mean " << g[i].mean(3) << ", Monte Carlo " << m[i].mean << " +- " << m[i].mean_se);
    CHECK(std::abs(g[i].mean(3) - m[i].mean - measured[i].mean_difference) <=
          4.0 * m[i].mean_se + 2.0 * measured[i].mean_se);
  }
}

}  // namespace

TEST_CASE("long: Prescribed speed: the friction pendulum's transient closure against Monte Carlo", "[models][long]") {
  compare(40000);
}

TEST_CASE("Prescribed speed: the friction pendulum's transient closure against Monte Carlo, short", "[models]") {
  compare(2000);  // the sanitizers' twin: the same path, a band of about +- 13 % on a variance
}

TEST_CASE("Prescribed speed: measure the friction pendulum's closure error", "[.measure]") {
  const Pendulum p = friction_pendulum();
  const std::vector<mc::TransientMoments> g = closure(p.system);
  const std::vector<Sampled> m = monte_carlo(p.system, 400000);
  for (std::size_t i = 0; i < m.size(); ++i)
    std::printf(
        "t = %g: closure mean %.6f var %.6f | MC mean %.6f +- %.6f var %.6f +- %.6f | {%.6f, %.6f, %.6f, %.6f}\n",
        g[i].time, g[i].mean(3), g[i].covariance(3, 3), m[i].mean, m[i].mean_se, m[i].variance, m[i].variance_se,
        g[i].mean(3) - m[i].mean, m[i].mean_se, g[i].covariance(3, 3) / m[i].variance - 1.0,
        m[i].variance_se / m[i].variance);
}
