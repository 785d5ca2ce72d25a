// [fem] The ch3 torsional FEM string with a top drive (torsional_bar top_drive = "controller", docs/control.md
// "Top drive on the FEM strings"), each against a reference that does not come from the solver:
//   (c) the first natural frequency of string + drive inertia against the bar with a lumped end inertia,
//       tan(beta) = -mu beta (written below);
//   (b) a zero-gain drive (a constant motor torque) without bit torque: angular momentum 1' M q' grows by exactly
//       the applied torque's impulse, and with no torque the string turns rigidly at the set speed;
//   (a) a stiff pi_speed loop reproduces the prescribed top speed's stick-slip within the bound derived below;
//   the delayed downhole bit speed is the undelayed one shifted by delay / dt steps, bit for bit.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/fem_test_support.hpp"
#include "support/end_inertia_mode.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::test::make_plugin;

/// A drive whose torque ignores every measurement (zero gains): T_m = the torque it was started with + `offset`.
/// It records what it is given for sample 0: the measurement instants and the (delayed) bit speed.
class ConstantTorque final : public drillsim::Controller {
 public:
  ConstantTorque(double offset, double delay) : offset_(offset), delay_(delay) {}
  drillsim::Status configure(const drillsim::ControllerSetup& setup) noexcept override {
    setup_ = setup;
    return drillsim::Status::ok();
  }
  [[nodiscard]] std::size_t state_size() const noexcept override { return 1; }
  [[nodiscard]] bool uses_bit_speed() const noexcept override { return delay_ >= 0.0; }
  [[nodiscard]] double downhole_delay() const noexcept override { return delay_ >= 0.0 ? delay_ : 0.0; }
  drillsim::Status initialise(std::size_t samples, const double* steady_torque, double* state) const noexcept override {
    for (std::size_t s = 0; s < samples; ++s) state[s] = steady_torque[s] + offset_;
    return drillsim::Status::ok();
  }
  drillsim::Status control(const drillsim::ControllerBlock& b) const noexcept override {
    for (std::size_t s = 0; s < b.samples; ++s) b.motor_torque[s] = b.state[s];
    times.push_back(b.time);
    top_speed.push_back(b.top_speed[0]);
    if (b.bit_speed != nullptr) bit_speed.push_back(b.bit_speed[0]);
    return drillsim::Status::ok();
  }
  drillsim::ControllerSetup setup_;
  mutable std::vector<double> times, top_speed, bit_speed;

 private:
  double offset_, delay_;
};

std::map<std::string, drillsim::Value> top_drive_run(double duration, const std::string& initial) {
  return {{"samples", std::int64_t{1}},
          {"dt", 2e-4},
          {"duration", duration},
          {"output_interval", 0.01},
          {"initial_state", initial},
          {"analysis_start", 0.5 * duration},
          {"leave_reference_time", 0.75 * duration},
          {"density_start", 0.5 * duration},
          {"density_end", duration}};
}

std::map<std::string, drillsim::Value> controlled_model(std::map<std::string, drillsim::Value> extra = {}) {
  std::map<std::string, drillsim::Value> p{
      {"frame", std::string("real")}, {"top_drive", std::string("controller")}, {"drive_inertia", 500.0}};
  for (auto& [k, v] : extra) p[k] = v;
  return p;
}

}  // namespace

TEST_CASE("top drive (c): first mode of a bar with a lumped end inertia, tan(beta) = -mu beta", "[fem][control]") {
  // Uniform bar, length L, free at the bit, inertia J_t at the top. theta = cos(k (L - x)) is free at x = L; the
  // top's equation J_t theta'' = G I_p theta_x at x = 0 gives -J_t omega^2 cos(kL) = G I_p k sin(kL), i.e. with
  // omega = c k, c^2 = G / rho, beta = kL and mu = J_t / (rho I_p L): tan(beta) = -mu beta, first root in
  // (pi/2, pi).
  const double L = 1000.0, D = 0.127, d = 0.095, rho = 7850.0, G = 7.6923e10;
  const double Ip = polar_moment(D, d), J_bar = rho * Ip * L;
  for (const double mu : {0.5, 2.0}) {
    const double beta = drillsim::test::end_inertia_first_root(mu), exact = beta * std::sqrt(G / rho) / L;
    const std::int64_t elements = 200;
    double consistent = 0.0, lumped = 0.0;
    for (const std::string mass : {"consistent", "lumped"}) {
      const auto model = make_plugin<drillsim::ElementModel>(
          "torsional_bar",
          controlled_model({{"drive_inertia", mu * J_bar},
                            {"mass", mass},
                            {"sections", std::vector<drillsim::ParameterSet>{section(L, D, d, elements, rho, G)}}}));
      REQUIRE(model->dof_count() == static_cast<std::size_t>(elements) + 1);
      REQUIRE(model->dof("top") == 0);
      const Assembled a = assemble(*model);
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(a.K, a.M, Eigen::EigenvaluesOnly);
      // The free-free string has the rigid rotation first (omega = 0), then the mode sought.
      CHECK(std::abs(modes.eigenvalues()(0)) < 1e-9 * modes.eigenvalues()(1));
      (mass == "consistent" ? consistent : lumped) = std::sqrt(modes.eigenvalues()(1));
    }
    // Element dispersion of a bar, relative (k h)^2 / 24 (consistent: high, lumped: low): the FEM brackets the
    // exact root and each is within twice that estimate.
    const double kh = beta / static_cast<double>(elements);
    CAPTURE(mu, beta, exact, consistent, lumped);
    CHECK(lumped < exact);
    CHECK(consistent > exact);
    CHECK(std::abs(consistent / exact - 1.0) < kh * kh / 12.0);
    CHECK(std::abs(lumped / exact - 1.0) < kh * kh / 12.0);
  }
}

TEST_CASE("top drive (b): zero-gain drive, no bit torque: rigid rotation and the momentum balance", "[fem][control]") {
  // alpha = 0 makes 1' C = beta 1' K = 0 and K 1 = 0 (free top): the only external torque on string + drive is
  // T_m, so 1' M q' grows by T_m per second exactly. Newmark's start takes the interface forces at t = 0 as zero
  // in a_0 (time_integrator.hpp), so the impulse up to t_N is T_m (t_N - dt / 2).
  const double omega = 10.0, dt = 2e-4, duration = 2.0, torque = 3.0e3;
  for (const double offset : {0.0, torque}) {
    auto context =
        seed_context(controlled_model({{"rayleigh_alpha", 0.0}, {"top_speed", omega}}), "newmark", -1.0, false);
    auto drive = std::make_shared<ConstantTorque>(offset, -1.0);
    context->single["controller"] = drive;
    run_solver(*context, top_drive_run(duration, "steady_slip"));
    const Sink& s = context->sink;
    const auto model = make_plugin<drillsim::ElementModel>("torsional_bar", controlled_model({{"top_speed", omega}}));
    const double inertia = assemble(*model).M.sum();  // 1' M 1: string + drive
    const double expected = inertia * omega + offset * (duration - 0.5 * dt);
    CAPTURE(offset, inertia, expected, s.at("controller.angular_momentum_end_N_m_s"));
    CHECK(std::abs(s.at("controller.angular_momentum_end_N_m_s") - expected) < 1e-10 * inertia * omega);
    CHECK(drive->setup_.drive_inertia == assemble(*model).M(0, 0));  // J_t + the top element's share
    if (offset == 0.0) {
      // No torque at all: the rigid rotation at the set speed is the exact solution; the bit's speed relative to
      // it (the seed-frame column) stays at rounding level.
      for (double v : s.column("deterministic_response", "bit_speed")) CHECK(std::abs(v) < 1e-9 * omega);
      CHECK(s.at("controller.top_speed_error_max_rad_s") < 1e-9 * omega);
    }
  }
}

TEST_CASE("top drive: the delayed downhole bit speed is the undelayed one, delay / dt steps later", "[fem][control]") {
  // The drive ignores what it reads, so the runs with and without delay have the same dynamics; the delayed
  // signal must then be the undelayed one shifted by D = delay / dt steps, bit for bit, and the initial bit speed
  // before t = delay.
  const double dt = 2e-4;
  const std::size_t D = 37;
  std::vector<std::shared_ptr<ConstantTorque>> drives;
  for (const double delay : {0.0, static_cast<double>(D) * dt}) {
    auto context = seed_context(controlled_model(), "central_difference", -1.0, true);
    drives.push_back(std::make_shared<ConstantTorque>(2.0e3, delay));
    context->single["controller"] = drives.back();
    run_solver(*context, top_drive_run(3.0, "steady_slip"));
    if (delay == 0.0) {
      // The undelayed signal is the bit's speed: at every output instant the relative speed u (the real frame's
      // absolute bit speed, the rock being fixed).
      const auto& time = context->sink.column("deterministic_response", "time");
      const auto& relative = context->sink.column("deterministic_response", "relative_speed");
      std::size_t compared = 0;
      for (std::size_t k = 1; k + 1 < time.size(); ++k) {
        const auto step = static_cast<std::size_t>(std::llround(time[k] / dt));
        REQUIRE(step + 1 < drives.back()->bit_speed.size());
        // The controller of step j + 1 reads the state of force instant j (CD: first controlled step j = 0).
        CHECK(drives.back()->times[step + 1] == Approx(time[k]).margin(1e-12));
        CHECK(drives.back()->bit_speed[step + 1] == Approx(relative[k]).margin(1e-12));
        ++compared;
      }
      CHECK(compared > 200);
    }
  }
  const auto& now = drives[0]->bit_speed;
  const auto& late = drives[1]->bit_speed;
  REQUIRE(now.size() == late.size());
  double range = 0.0;
  for (std::size_t k = 0; k < now.size(); ++k) {
    CHECK(late[k] == (k < D ? now[0] : now[k - D]));
    range = std::max(range, std::abs(now[k] - now[0]));
  }
  CHECK(range > 1.0);  // the bit speed moves (stick-slip), so the shift is seen
  // A delay that is not a whole number of steps is refused, naming the key.
  auto context = seed_context(controlled_model(), "central_difference", -1.0, true);
  context->single["controller"] = std::make_shared<ConstantTorque>(0.0, 1.5 * dt);
  auto solver = make_plugin<drillsim::Solver>("torsional_monte_carlo", top_drive_run(3.0, "steady_slip"));
  const drillsim::Status status = solver->run(*context);
  REQUIRE_FALSE(status);
  CHECK_THAT(status.message(), Catch::Contains("measurement_delay"));
}

TEST_CASE("top drive (a): a stiff pi_speed loop reproduces the prescribed top speed within the derived bound",
          "[fem][control]") {
  // Lumped mass: the top node's equation is M_tt Omega_t' = T_m - T_s exactly (T_s: the string's torque on it).
  // The loop kp = 2 a M_tt, ki = a^2 M_tt is critically damped on M_tt at the rate a, so the speed error is
  // e = -s / (M_tt (s + a)^2) dT_s. The impulse response (1 - a t) e^(-a t) / M_tt has the L1 norm 2 / (e a M_tt),
  // so |e| <= 2 max|dT_s| / (e a M_tt) (dT_s: the change of T_s from its start), and the top's angle lag
  // (1 / (s + a)^2, L1 norm 1 / a^2) is at most max|dT_s| / (a^2 M_tt). A stick phase ends when the top has wound
  // the string to the break-out torque, so the lag moves each transition by at most lag / Omega; the bound used
  // below for the first transitions is that plus 2 dt (the sampling lag of the digital drive and the
  // transition's location inside a step). The discrete loop (one step of measurement lag, a dt = 0.04) is allowed
  // 10 % over the continuous bound.
  const double omega = 10.0, a = 200.0, dt = 2e-4, duration = 12.0;
  const std::map<std::string, drillsim::Value> common{{"mass", std::string("lumped")}, {"frame", std::string("real")}};
  auto prescribed = seed_context(common, "central_difference", -1.0, true);
  run_solver(*prescribed, top_drive_run(duration, "rest"));

  auto model_parameters = controlled_model(common);
  const auto model = make_plugin<drillsim::ElementModel>("torsional_bar", model_parameters);
  const double M_tt = assemble(*model).M(0, 0);
  auto controlled = seed_context(model_parameters, "central_difference", -1.0, true);
  controlled->single["controller"] = make_plugin<drillsim::Controller>("pi_speed", {{"max_torque", 1e9},
                                                                                    {"max_power", 1e12},
                                                                                    {"tuning", std::string("given")},
                                                                                    {"speed_gain", 2.0 * a * M_tt},
                                                                                    {"integral_gain", a * a * M_tt}});
  auto whole_run = top_drive_run(duration, "rest");
  whole_run["analysis_start"] = 0.0;  // the top's speed error over the whole run, the start's load included
  run_solver(*controlled, whole_run);
  const Sink& p = prescribed->sink;
  const Sink& c = controlled->sink;
  const double torque_change = c.at("controller.surface_torque_change_max_N_m");
  const double speed_bound = 2.0 * torque_change / (std::exp(1.0) * a * M_tt);
  const double lag_bound = torque_change / (a * a * M_tt);
  CAPTURE(M_tt, torque_change, speed_bound, lag_bound, c.at("controller.top_speed_error_max_rad_s"));
  CHECK(c.at("controller.saturated_step_fraction") == 0.0);
  CHECK(torque_change > 1e3);  // stick-slip loads the top: the bound is tested on a moving torque
  CHECK(c.at("controller.top_speed_error_max_rad_s") <= 1.1 * speed_bound);
  // The loop is loaded, not idle: the error reaches 8 % of the worst case (the bound is for a step in T_s, the
  // break-out's drop is one).
  CHECK(c.at("controller.top_speed_error_max_rad_s") > 1e-2 * speed_bound);
  // The first transitions of the two runs (the runs start alike; later cycles drift in phase).
  const auto& time_p = p.column("deterministic_transitions", "time");
  const auto& time_c = c.column("deterministic_transitions", "time");
  REQUIRE(time_p.size() >= 4);
  REQUIRE(time_c.size() >= 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CAPTURE(k, time_p[k], time_c[k]);
    CHECK(std::abs(time_p[k] - time_c[k]) <= static_cast<double>(k + 1) * lag_bound / omega + 2.0 * dt);
  }
}
