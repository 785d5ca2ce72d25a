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

TEST_CASE("long: linear string, white-noise bit torque: MC variance vs the Lyapunov solution", "[fem][long]") {
  // A coarse string with mass-proportional damping only: every mode decays at zeta w = alpha / 2 = 1 1/s, so
  // the transient's share of the variance is below e^-8 = 3e-4 from t = 4 s. The centred velocity of eq 3.10 has
  // a weak error: for a mode with damping c = 2 zeta w its stationary variance is the exact one over
  // (1 + c dt / 2) (and (sin(w dt) / w dt)^2 for its frequency), here < 0.1 % and < 0.4 % at dt = 1e-3, below
  // half a standard error of the window's variance (about 0.9 %, below). (With beta = 0.01 the highest modes
  // have c dt / 2 ~ 0.1 and the bias reaches -5 % at dt = 2e-3: docs/torsional-fem.md.)
  const std::vector<drillsim::ParameterSet> sections{section(1000.0, 0.127, 0.095, 4),
                                                     section(200.0, 0.2286, 0.0762, 2)};
  const std::map<std::string, drillsim::Value> model{
      {"sections", sections}, {"rayleigh_alpha", 2.0}, {"rayleigh_beta", 0.0}};
  const double S0 = 15.0, dt = 1e-3, duration = 8.0, output_interval = 0.5, window_start = 4.0;
  const std::int64_t samples = 4000;
  for (const std::string integrator : {"central_difference", "newmark"}) {
    CAPTURE(integrator);
    auto context = seed_context(model, integrator, S0, false);
    run_solver(*context, {{"samples", samples},
                          {"dt", dt},
                          {"duration", duration},
                          {"output_interval", output_interval},
                          {"analysis_start", 1.0},
                          {"leave_reference_time", 5.0},
                          {"density_start", 5.0},
                          {"density_end", 8.0}});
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

    const auto& time = sink.column("mean_response", "time");
    const auto& speed_std = sink.column("mean_response", "bit_speed_std");
    const auto& angle_std = sink.column("mean_response", "bit_angle_std");
    // The variance averaged over the stationary window t_j in [4 s, 8 s] (9 outputs, 0.5 s apart) against the
    // exact one, in standard errors computed here, not assumed: the response is Gaussian (linear system,
    // Gaussian input), so the sample variances at t_i and t_j from the same N paths have covariance
    // 2 R(t_i - t_j)^2 / (N - 1), with R(tau) = (exp(A tau) P)_bb the exact stationary autocovariance.
    // The window mean then has SE^2 = 2 / (N - 1) / m^2 sum_ij R(t_i - t_j)^2. With N = 4000 this is 0.79 % of
    // the speed variance and 1.10 % of the angle variance (the angle decorrelates more slowly; a single time:
    // 2.2 %), so k = 4 standard errors is 3.2 % and 4.4 %, and a 5 % error in a variance (2.5 % in a std) is
    // 6.4 and 4.5 SE from the reference: it fails (checked by scaling the exact variance by 0.95 and 1.05).
    std::vector<std::size_t> window;
    for (std::size_t j = 0; j < time.size(); ++j)
      if (time[j] >= window_start - 1e-9) window.push_back(j);
    REQUIRE(window.size() >= 8);
    const auto m = static_cast<Eigen::Index>(window.size());
    const Eigen::MatrixXd step = drillsim::linear::discrete_covariance_map(A, Q, output_interval).transition;
    std::vector<Eigen::MatrixXd> lagged{P};  // exp(A k output_interval) P, k = 0 .. m - 1
    for (Eigen::Index k = 1; k < m; ++k) lagged.push_back(step * lagged.back());
    const double n_samples = static_cast<double>(samples);
    const auto z_window = [&](const std::vector<double>& sample_std, Eigen::Index dof) {
      double mean = 0.0, sum_r2 = 0.0;
      for (const std::size_t j : window) mean += sample_std[j] * sample_std[j] / static_cast<double>(m);
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < m; ++j)
          sum_r2 += std::pow(lagged[static_cast<std::size_t>(std::abs(i - j))](dof, dof), 2);
      const double se = std::sqrt(2.0 / (n_samples - 1.0) * sum_r2) / static_cast<double>(m);
      const double exact = P(dof, dof);
      CAPTURE(dof, exact, mean, se / exact);
      CHECK(se / exact < 0.0115);  // the resolution claimed above
      return (mean - exact) / se;
    };
    const double z_speed = z_window(speed_std, n + bit);
    const double z_angle = z_window(angle_std, bit);
    CAPTURE(speed_variance, angle_variance, z_speed, z_angle);
    CHECK(std::abs(z_speed) < 4.0);
    CHECK(std::abs(z_angle) < 4.0);
    // The mean is the deterministic reference (the noise has zero mean): within 4 standard errors.
    const auto& mean_angle = sink.column("mean_response", "bit_angle_mean");
    const auto& reference_angle = sink.column("deterministic_response", "bit_angle");
    CHECK(std::abs(mean_angle.back() - reference_angle.back()) < 4.0 * angle_std.back() / std::sqrt(n_samples));
  }
}
