// [models] The stochastic schemes' steps (drillsim/time_integrator.hpp: euler_maruyama_step, stochastic_heun_step,
// the plugins' StochasticStepper) on the undamped oscillator q'' = -w^2 q + xi, against their one-step maps written
// out by hand: Heun's z + dt F(z) + dt^2 A F(z) / 2 with the noise held in both stages, the semi-implicit
// Euler-Maruyama's velocity-first update; and the stages they call the rates at.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/sdk.hpp>
#include <drillsim/time_integrator.hpp>
#include <memory>
#include <vector>

#include "engines/model/model_system.hpp"
#include "support/plugin_fixture.hpp"

namespace {

using drillsim::test::make_plugin;

/// q'' = -w^2 q + xi for a block of samples; records the stages and times it is called at.
class Oscillator final : public drillsim::StochasticRates {
 public:
  Oscillator(double omega2, std::vector<double> xi) : omega2_(omega2), xi_(std::move(xi)) {}
  drillsim::Status rates(int stage, double time, const double* q, const double* v, double* a) noexcept override {
    stages.push_back(stage);
    times.push_back(time);
    for (std::size_t s = 0; s < xi_.size(); ++s) a[s] = -omega2_ * (q != nullptr ? q[s] : v[s]) + xi_[s];
    return drillsim::Status::ok();
  }
  std::vector<int> stages;
  std::vector<double> times;

 private:
  double omega2_;
  std::vector<double> xi_;
};

struct Block {
  std::vector<double> q, v, a0, a1, q1, v1;
  explicit Block(std::vector<double> q0, std::vector<double> v0)
      : q(std::move(q0)), v(std::move(v0)), a0(q.size()), a1(q.size()), q1(q.size()), v1(q.size()) {}
  drillsim::StochasticStep step(double time, double dt, bool first_order) {
    drillsim::StochasticStep out;
    out.values = q.size();
    out.time = time;
    out.dt = dt;
    out.displacement = first_order ? nullptr : q.data();
    out.velocity = v.data();
    out.rate = a0.data();
    out.predicted_rate = a1.data();
    out.predicted_displacement = first_order ? nullptr : q1.data();
    out.predicted_velocity = v1.data();
    return out;
  }
};

}  // namespace

TEST_CASE("stochastic Heun step: the predictor-corrector map with the noise held over the step", "[models]") {
  const double w2 = 4.0, dt = 0.01, t = 1.5;
  const std::vector<double> q0 = {1.0, -0.3}, v0 = {0.2, 0.7}, xi = {0.5, -2.0};
  Oscillator rates(w2, xi);
  Block block(q0, v0);
  REQUIRE(drillsim::stochastic_heun_step(rates, block.step(t, dt, false)));
  CHECK(rates.stages == std::vector<int>{0, 1});
  CHECK(rates.times == std::vector<double>{t, t + dt});
  for (std::size_t s = 0; s < q0.size(); ++s) {
    const double a0 = -w2 * q0[s] + xi[s];
    const double q1 = q0[s] + dt * v0[s], v1 = v0[s] + dt * a0, a1 = -w2 * q1 + xi[s];
    CHECK(block.q[s] == Approx(q0[s] + 0.5 * dt * (v0[s] + v1)).epsilon(1e-15));
    CHECK(block.v[s] == Approx(v0[s] + 0.5 * dt * (a0 + a1)).epsilon(1e-15));
    // The same as the linear map's second-order Taylor polynomial: q + dt v + dt^2 a0 / 2 exactly for this F.
    CHECK(block.q[s] == Approx(q0[s] + dt * v0[s] + 0.5 * dt * dt * a0).epsilon(1e-14));
  }
}

TEST_CASE("Euler-Maruyama step: velocity first, then displacement, and a first-order rate alone", "[models]") {
  const double w2 = 9.0, dt = 0.02;
  const std::vector<double> q0 = {0.4}, v0 = {-1.0}, xi = {3.0};
  Oscillator rates(w2, xi);
  Block block(q0, v0);
  REQUIRE(drillsim::euler_maruyama_step(rates, block.step(0.0, dt, false)));
  CHECK(rates.stages == std::vector<int>{0});
  const double v1 = v0[0] + dt * (-w2 * q0[0] + xi[0]);
  CHECK(block.v[0] == Approx(v1).epsilon(1e-15));
  CHECK(block.q[0] == Approx(q0[0] + dt * v1).epsilon(1e-15));  // the new velocity: symplectic Euler
  // First order, w' = -w2 w + xi: one explicit Euler step, the displacement untouched.
  Oscillator first(w2, xi);
  Block rate_block(q0, v0);
  REQUIRE(drillsim::euler_maruyama_step(first, rate_block.step(0.0, dt, true)));
  CHECK(rate_block.v[0] == Approx(v0[0] + dt * (-w2 * v0[0] + xi[0])).epsilon(1e-15));
  CHECK(rate_block.q[0] == q0[0]);
}

TEST_CASE("the scheme plugins and monte_carlo's default step with the SDK's functions, bit for bit", "[models]") {
  namespace mc = drillsim::model_mc;
  const double dt = 0.005;
  const std::vector<double> q0 = {0.3, -1.1, 2.0}, v0 = {0.0, 0.4, -0.2}, xi = {1.0, 0.0, -0.5};
  struct Case {
    const char* plugin;
    mc::Scheme scheme;
  };
  for (const Case& c :
       {Case{"stochastic_heun", mc::Scheme::heun}, Case{"euler_maruyama", mc::Scheme::euler_maruyama}}) {
    auto plugin = make_plugin<drillsim::Solver>(c.plugin);
    const auto* stepper = dynamic_cast<const drillsim::StochasticStepper*>(plugin.get());
    REQUIRE(stepper != nullptr);
    Oscillator from_plugin(2.0, xi), builtin(2.0, xi);
    Block a(q0, v0), b(q0, v0);
    for (int k = 0; k < 100; ++k) {
      REQUIRE(stepper->step(from_plugin, a.step(k * dt, dt, false)));
      REQUIRE(mc::builtin_stepper(c.scheme).step(builtin, b.step(k * dt, dt, false)));
    }
    CHECK(a.q == b.q);
    CHECK(a.v == b.v);
  }
}
