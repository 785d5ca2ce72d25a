// [fem] The linear string under white noise at the bit (no friction): the Monte Carlo variance of the bit's
// speed and angle against the exact stationary covariance of the assembled system (Lyapunov equation,
// drillsim/linear_response.hpp), within bounds from the sample size.
#include <catch2/catch.hpp>
#include <cmath>
#include <drillsim/linear_response.hpp>

#include "fem/fem_test_support.hpp"

namespace {

using namespace drillsim::test::fem;
using drillsim::test::make_plugin;

}  // namespace

TEST_CASE("linear string, white-noise bit torque: MC variance vs the Lyapunov solution", "[fem]") {
  // A coarse string with mass-proportional damping only: every mode decays at zeta w = alpha / 2 = 1 1/s, so
  // the transient's share of the variance is e^-20 after 10 s. The centred velocity of eq 3.10 has a weak
  // error: for a mode with damping c = 2 zeta w its stationary variance is the exact one over (1 + c dt / 2)
  // (and (sin(w dt) / w dt)^2 for its frequency), here < 0.2 % and < 1.6 %, below a third of the standard
  // error of a variance from 600 samples (5.8 %). (With beta = 0.01 the highest modes have c dt / 2 ~ 0.1 and
  // the bias reaches -5 % at this dt: docs/torsional-fem.md.)
  const std::vector<drillsim::ParameterSet> sections{section(1000.0, 0.127, 0.095, 4),
                                                     section(200.0, 0.2286, 0.0762, 2)};
  const std::map<std::string, drillsim::Value> model{
      {"sections", sections}, {"rayleigh_alpha", 2.0}, {"rayleigh_beta", 0.0}};
  const double S0 = 15.0, dt = 2e-3, duration = 10.0;
  const std::int64_t samples = 600;
  for (const std::string integrator : {"central_difference", "newmark"}) {
    CAPTURE(integrator);
    auto context = seed_context(model, integrator, S0, false);
    run_solver(*context, {{"samples", samples},
                          {"dt", dt},
                          {"duration", duration},
                          {"output_interval", 0.5},
                          {"analysis_start", 1.0},
                          {"leave_reference_time", 5.0},
                          {"density_start", 5.0},
                          {"density_end", 10.0}});
    const Sink& sink = context->sink;

    // Exact stationary covariance of z = [q; q'] for the torque density S0 at the bit, with the damping written
    // here (C = alpha M, eq 3.4 with beta = 0), not the model's C: a wrong damping line in the model then shows
    // as a wrong variance. M and K are checked on their own (test_torsional_bar.cpp: exact frequencies).
    const Assembled a = assemble(*std::dynamic_pointer_cast<drillsim::ElementModel>(context->single["model"]));
    const auto n = a.M.rows(), bit = n - 1;
    const Eigen::MatrixXd A = drillsim::linear::state_matrix(a.M, 2.0 * a.M, a.K);
    const Eigen::MatrixXd Q = drillsim::linear::force_noise_intensity(a.M, bit, S0);
    const Eigen::MatrixXd P = drillsim::linear::stationary_covariance(A, Q);
    const double speed_variance = P(n + bit, n + bit), angle_variance = P(bit, bit);

    const auto& speed_std = sink.column("mean_response", "bit_speed_std");
    const auto& angle_std = sink.column("mean_response", "bit_angle_std");
    // The response is Gaussian (linear system, Gaussian input): SE(s^2) = sigma^2 sqrt(2 / (N - 1)).
    const double n_samples = static_cast<double>(samples);
    const auto z_score = [&](double sample_std, double exact) {
      return (sample_std * sample_std - exact) / (exact * std::sqrt(2.0 / (n_samples - 1.0)));
    };
    const double z_speed = z_score(speed_std.back(), speed_variance);
    const double z_angle = z_score(angle_std.back(), angle_variance);
    CAPTURE(speed_variance, speed_std.back() * speed_std.back(), z_speed, angle_variance, z_angle);
    CHECK(std::abs(z_speed) < 4.0);
    CHECK(std::abs(z_angle) < 4.0);
    // A second, nearly independent time (the speed decorrelates within ~1 s): 3 s earlier.
    const std::size_t earlier = speed_std.size() - 7;
    CHECK(std::abs(z_score(speed_std[earlier], speed_variance)) < 4.0);
    // The mean is the deterministic reference (the noise has zero mean): within 4 standard errors.
    const auto& mean_angle = sink.column("mean_response", "bit_angle_mean");
    const auto& reference_angle = sink.column("deterministic_response", "bit_angle");
    CHECK(std::abs(mean_angle.back() - reference_angle.back()) < 4.0 * angle_std.back() / std::sqrt(n_samples));
  }
}
