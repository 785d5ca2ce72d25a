// Solver `linear_monte_carlo`: Monte Carlo of a linear model M u'' + C u' + K u = f(t) driven by a random
// input at one DOF, integrated by Newmark's average-acceleration rule. For a white-noise input it also
// computes the exact transient and stationary covariance (Van Loan map, Lyapunov equation) and reports
// how far the Monte Carlo estimate lies from it in standard errors: the quickstart's self-check.
// Optionally it stops adaptively (drillsim/adaptive_sampling.hpp) on the final response and velocity.
#include <Eigen/Dense>
#include <cmath>
#include <drillsim/adaptive_sampling.hpp>
#include <drillsim/linear_response.hpp>
#include <drillsim/sdk.hpp>
#include <drillsim/statistics.hpp>
#include <string>

namespace {

using drillsim::Status;

constexpr double two_pi = 6.283185307179586476925286766559;

class LinearMonteCarlo final : public drillsim::Solver {
 public:
  static drillsim::Schema schema() {
    drillsim::Schema schema{
        drillsim::integer("samples", "number of Monte Carlo samples").at_least(2).otherwise(std::int64_t{4000}),
        drillsim::real("dt", "s", "time step").above(0.0),
        drillsim::real("duration", "s", "simulated time span").above(0.0),
        drillsim::integer("output_points", "output times, evenly spaced over the duration")
            .at_least(1)
            .otherwise(std::int64_t{200}),
        drillsim::text("response_dof", "model DOF role whose response is reported").otherwise(std::string("response")),
        drillsim::text("response_unit", "SI unit of that DOF (names the summary keys)").otherwise(std::string("m")),
        drillsim::choice("initial_state", {"rest", "stationary"},
                         "start from rest, or from the exact stationary distribution (white noise only)")
            .otherwise(std::string("rest")),
    };
    drillsim::adaptive::add_parameters(schema);
    return schema;
  }
  static std::vector<drillsim::Slot> slots() {
    return {{"model", drillsim::PluginKind::element_model, true, false, "the linear structure"},
            {"excitation", drillsim::PluginKind::random_input, true, false,
             "force at the model's 'excitation' DOF (N, or N m for a rotational DOF)"}};
  }

  explicit LinearMonteCarlo(const drillsim::ParameterSet& p)
      : samples_(static_cast<std::uint64_t>(p.integer("samples"))),
        dt_(p.real("dt")),
        duration_(p.real("duration")),
        output_points_(static_cast<std::size_t>(p.integer("output_points"))),
        response_dof_(p.text("response_dof")),
        unit_(p.text("response_unit")),
        start_stationary_(p.text("initial_state") == "stationary") {
    steps_ = drillsim::whole_count(duration_, dt_, "dt", "the number of steps duration / dt");
    if (steps_ % output_points_ != 0)
      throw drillsim::ParameterError("output_points", "output_points = " + std::to_string(output_points_) +
                                                          " does not divide the number of steps duration / dt = " +
                                                          std::to_string(steps_) + " (rule: a whole stride)");
    adaptive_ = drillsim::adaptive::read_settings(p, samples_, quantity_names());
  }

  Status validate(drillsim::StudyContext& context, drillsim::ConfigReport& report) noexcept override {
    try {
      check_rules(context, report);
      return Status::ok();
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

  Status run(drillsim::StudyContext& context) noexcept override {
    try {
      drillsim::RunReport report(context);
      check_rules(context, report);
      DRILLSIM_TRY(report.status());
      return run_checked(context);
    } catch (const std::exception& error) {
      return Status::failure(error.what());
    }
  }

 private:
  /// What run_checked() relies on, stated before any sample is drawn.
  void check_rules(drillsim::StudyContext& context, drillsim::ConfigReport& report) const {
    auto* model = context.get<drillsim::ElementModel>("model");
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const auto n = static_cast<Eigen::Index>(model->dof_count());
    Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
    const Status assembled = model->assemble(M.data(), C.data(), K.data());
    if (!assembled) return report.failed("model", assembled);
    drillsim::require_dof_roles(report, *model, {drillsim::dof_roles::excitation}, "linear_monte_carlo's force");
    if (model->dof(response_dof_) < 0)
      report.error("response_dof", "the model has no DOF named '" + response_dof_ + "'");
    // Newmark's average acceleration is stable for any dt but its period error is (omega dt)^2 / 12: above
    // omega dt = 1 the response is no longer the model's, however many samples run.
    const Eigen::VectorXd omega_squared = Eigen::MatrixXd(M.inverse() * K).eigenvalues().real();
    const double omega_max = std::sqrt(std::max(0.0, omega_squared.maxCoeff()));
    if (omega_max * dt_ > 1.0)
      report.warning("dt", "omega_max dt = " + std::to_string(omega_max * dt_) +
                               " > 1: Newmark's period error (omega dt)^2 / 12 exceeds 8 % (use dt <= " +
                               std::to_string(1.0 / omega_max) + " s)");
    const double variance = excitation->variance(dt_), mean = excitation->mean(dt_);
    if (!std::isfinite(variance) || !std::isfinite(mean) || !std::isfinite(variance * dt_))
      report.error_at("excitation", "",
                      "its mean or variance at dt = " + std::to_string(dt_) + " s is not a finite number (mean " +
                          std::to_string(mean) + ", variance " + std::to_string(variance) + ")");
    if (start_stationary_ && !(excitation->is_process() && excitation->state_size() == 0 && mean == 0.0))
      report.error("initial_state", "\"stationary\" needs a zero-mean white-noise excitation");
    const std::uint64_t most = adaptive_.enabled() ? adaptive_.max_samples : samples_;
    drillsim::require_memory(report, adaptive_.enabled() ? "max_samples" : "samples",
                             16.0 * static_cast<double>(most) * static_cast<double>(output_points_),
                             std::to_string(most) + " samples x " + std::to_string(2 * output_points_) + " outputs");
  }

  Status run_checked(drillsim::StudyContext& context) {
    auto* model = context.get<drillsim::ElementModel>("model");
    auto* excitation = context.get<drillsim::RandomInput>("excitation");
    const auto n = static_cast<Eigen::Index>(model->dof_count());
    Eigen::MatrixXd M(n, n), C(n, n), K(n, n);
    DRILLSIM_TRY(model->assemble(M.data(), C.data(), K.data()));
    const std::ptrdiff_t force_dof = model->dof("excitation");
    const std::ptrdiff_t response_dof = model->dof(response_dof_);

    // Newmark average acceleration (beta = 1/4, gamma = 1/2): unconditionally stable, period error
    // O((omega dt)^2), which the exact comparison below makes visible if dt is too coarse.
    const double beta = 0.25, gamma = 0.5;
    const Eigen::MatrixXd effective_inverse = (M + gamma * dt_ * C + beta * dt_ * dt_ * K).inverse();
    const Eigen::MatrixXd mass_inverse = M.inverse();
    const std::size_t stride = steps_ / output_points_;
    const std::size_t values = 2 * output_points_;  // response and its velocity at each output time
    const std::uint64_t seed = context.seed(), stream = context.stream("excitation");
    const std::size_t state_size = excitation->state_size();

    // Exact transient covariance from the initial state, output interval by output interval (only for white noise).
    const double variance_dt = excitation->variance(dt_), variance_half = excitation->variance(0.5 * dt_);
    const bool white = excitation->is_process() && state_size == 0 && excitation->mean(dt_) == 0.0 &&
                       std::abs(variance_half * 0.5 - variance_dt) <= 1e-12 * variance_dt;
    const double S0 = variance_dt * dt_ / two_pi;
    // A random variable is drawn once per sample and held: a random constant force (docs/config.md). Its exact
    // response is z(t) = g(t) F with g' = A g + b, g(0) = 0, so var z(t) = g g^T var F: over one output interval
    // g <- Phi g + A^-1 (Phi - I) b (exact for a constant force; A is invertible for K positive definite).
    const bool constant_force = !excitation->is_process();
    Eigen::VectorXd gain, interval_gain;
    Eigen::MatrixXd interval_transition;
    if (constant_force) {
      const Eigen::MatrixXd A = drillsim::linear::state_matrix(M, C, K);
      const Eigen::MatrixXd no_noise = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      interval_transition =
          drillsim::linear::discrete_covariance_map(A, no_noise, dt_ * static_cast<double>(stride)).transition;
      Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
      b.tail(n) = M.inverse().col(force_dof);
      interval_gain = A.fullPivLu().solve((interval_transition - Eigen::MatrixXd::Identity(2 * n, 2 * n)) * b);
      gain = Eigen::VectorXd::Zero(2 * n);
    }
    Eigen::MatrixXd P, stationary;
    drillsim::linear::DiscreteMap map;
    if (white) {
      const Eigen::MatrixXd A = drillsim::linear::state_matrix(M, C, K);
      const Eigen::MatrixXd Q = drillsim::linear::force_noise_intensity(M, force_dof, S0);
      map = drillsim::linear::discrete_covariance_map(A, Q, dt_ * static_cast<double>(stride));
      stationary = drillsim::linear::stationary_covariance(A, Q);
      P = start_stationary_ ? stationary : Eigen::MatrixXd::Zero(2 * n, 2 * n);
    } else if (!constant_force) {
      context.warn("the excitation is not zero-mean white noise: no exact covariance to compare against");
    }
    if (start_stationary_ && !white)
      return Status::invalid("[solver] initial_state = \"stationary\" needs a zero-mean white-noise excitation");
    // Initial state drawn as L g with L L^T = P_stationary and g standard normal, from its own stream.
    Eigen::MatrixXd initial_factor;
    if (start_stationary_) initial_factor = Eigen::LLT<Eigen::MatrixXd>(stationary).matrixL();
    const std::uint64_t initial_stream = context.stream("solver.initial_state");

    auto kernel = [&](std::uint64_t first, std::size_t count, double* out) -> Status {
      const auto B = static_cast<Eigen::Index>(count);
      Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n, B), v = u, a = u, rhs(n, B);
      std::vector<double> force(count), state(count * state_size, 0.0);
      drillsim::RandomRequest request;
      request.seed = seed;
      request.stream = stream;
      request.first_sample = first;
      request.sample_count = count;
      request.dt = dt_;
      request.state = state.data();
      request.values = force.data();
      auto draw = [&](std::uint64_t step) -> Status {
        request.step = step;
        return excitation->draw(request);
      };
      if (start_stationary_) {
        Eigen::VectorXd g(2 * n);
        for (Eigen::Index s = 0; s < B; ++s) {
          for (Eigen::Index k = 0; k < 2 * n; k += 4) {
            const auto z = drillsim::standard_normals({seed, initial_stream, first + static_cast<std::uint64_t>(s), 0},
                                                      static_cast<std::uint64_t>(k / 4));
            for (Eigen::Index r = 0; r < 4 && k + r < 2 * n; ++r) g(k + r) = z[static_cast<std::size_t>(r)];
          }
          const Eigen::VectorXd z0 = initial_factor * g;
          u.col(s) = z0.head(n);
          v.col(s) = z0.tail(n);
        }
      }
      DRILLSIM_TRY(draw(0));
      for (Eigen::Index s = 0; s < B; ++s) {
        rhs.col(s) = -C * v.col(s) - K * u.col(s);
        rhs(force_dof, s) += force[s];
      }
      a.noalias() = mass_inverse * rhs;
      for (std::size_t step = 1; step <= steps_; ++step) {
        if (!constant_force) DRILLSIM_TRY(draw(step));
        u += dt_ * v + (0.5 - beta) * dt_ * dt_ * a;  // predictors
        v += (1.0 - gamma) * dt_ * a;
        rhs.noalias() = -C * v - K * u;
        for (Eigen::Index s = 0; s < B; ++s) rhs(force_dof, s) += force[s];
        a.noalias() = effective_inverse * rhs;
        u += beta * dt_ * dt_ * a;
        v += gamma * dt_ * a;
        if (step % stride == 0) {
          const std::size_t j = step / stride - 1;
          for (Eigen::Index s = 0; s < B; ++s) {
            out[s * values + j] = u(response_dof, s);
            out[s * values + output_points_ + j] = v(response_dof, s);
          }
          if (!u.allFinite())
            return Status::error(
                drillsim::StatusCode::diverged,
                "response not finite at t = " + std::to_string(step * dt_) + " s (step " + std::to_string(step) + ")");
        }
      }
      return Status::ok();
    };
    // Per-sample values the stopping rule can watch. The response starts at rest with a zero-mean force, so
    // the mean of its square estimates the variance and that mean's standard error is the variance's.
    const std::size_t final_u = output_points_ - 1, final_v = 2 * output_points_ - 1;
    const std::vector<std::string> names = quantity_names();
    const std::vector<drillsim::adaptive::Quantity> quantities = {
        drillsim::adaptive::column(names[0], final_u),
        {names[1], [final_u](const double* row) { return row[final_u] * row[final_u]; }},
        drillsim::adaptive::column(names[2], final_v),
        {names[3], [final_v](const double* row) { return row[final_v] * row[final_v]; }},
    };
    std::vector<double> results;
    drillsim::adaptive::Outcome outcome;
    DRILLSIM_TRY(
        drillsim::adaptive::map_samples(context, adaptive_, samples_, values, kernel, quantities, results, outcome));
    drillsim::adaptive::report(context, outcome);
    const std::uint64_t samples = outcome.samples;

    drillsim::Table table;
    table.name = "response_statistics";
    table.doc = "Monte Carlo mean and variance of the response vs the exact transient variance";
    const std::string u2 = unit_ + "^2", v2 = "(" + unit_ + "/s)^2";
    std::vector<double> time, mean, var, var_se, var_exact, vvar, vvar_exact, low, high;
    std::vector<double> column(samples);
    drillsim::stats::Moments last_x, last_v;
    for (std::size_t j = 0; j < output_points_; ++j) {
      for (std::uint64_t s = 0; s < samples; ++s) column[s] = results[s * values + j];
      const auto mx = drillsim::stats::moments(column.data(), column.size());
      for (std::uint64_t s = 0; s < samples; ++s) column[s] = results[s * values + output_points_ + j];
      const auto mv = drillsim::stats::moments(column.data(), column.size());
      time.push_back(static_cast<double>((j + 1) * stride) * dt_);
      mean.push_back(mx.mean);
      var.push_back(mx.std * mx.std);
      var_se.push_back(2.0 * mx.std * mx.std_stderr);  // delta method: SE(s^2) = 2 s SE(s)
      low.push_back(var.back() - 2.0 * var_se.back());
      high.push_back(var.back() + 2.0 * var_se.back());
      vvar.push_back(mv.std * mv.std);
      if (white) {
        P = map.transition * P * map.transition.transpose() + map.noise_covariance;
        var_exact.push_back(P(response_dof, response_dof));
        vvar_exact.push_back(P(n + response_dof, n + response_dof));
      } else if (constant_force) {
        gain = interval_transition * gain + interval_gain;
        var_exact.push_back(gain(response_dof) * gain(response_dof) * variance_dt);
        vvar_exact.push_back(gain(n + response_dof) * gain(n + response_dof) * variance_dt);
      }
      last_x = mx;
      last_v = mv;
    }
    table.columns = {{"time", "s", time},
                     {"mean", unit_, mean},
                     {"variance_mc", u2, var},
                     {"variance_mc_stderr", u2, var_se},
                     {"variance_mc_minus_2se", u2, low},
                     {"variance_mc_plus_2se", u2, high},
                     {"velocity_variance_mc", v2, vvar}};
    const bool exact = white || constant_force;
    if (exact) {
      table.columns.push_back({"variance_exact", u2, var_exact});
      table.columns.push_back({"velocity_variance_exact", v2, vvar_exact});
    }
    auto& sink = context.results();
    sink.table(table);

    const std::string su2 = unit_ + "2", sv2 = unit_ + "2_per_s2";
    sink.scalar("samples", static_cast<double>(samples));
    sink.scalar("final_time_s", duration_);
    sink.scalar("response_variance_mc_" + su2, var.back());
    sink.scalar("response_variance_mc_stderr_" + su2, var_se.back());
    sink.scalar("velocity_variance_mc_" + sv2, last_v.std * last_v.std);
    sink.scalar("velocity_variance_mc_stderr_" + sv2, 2.0 * last_v.std * last_v.std_stderr);
    if (white) {
      sink.scalar("excitation_S0", S0);
      sink.scalar("response_variance_exact_stationary_" + su2, stationary(response_dof, response_dof));
    }
    if (exact) {
      sink.scalar("response_variance_exact_" + su2, var_exact.back());
      sink.scalar("response_variance_z", (var.back() - var_exact.back()) / var_se.back());
      sink.scalar("velocity_variance_exact_" + sv2, vvar_exact.back());
      sink.scalar("velocity_variance_z",
                  (last_v.std * last_v.std - vvar_exact.back()) / (2.0 * last_v.std * last_v.std_stderr));
    }
    for (const auto& [name, value] : model->derived_quantities()) sink.scalar("model." + name, value);

    drillsim::SampleSet final_response;
    final_response.name = "response_final_" + unit_;
    final_response.unit = unit_;
    final_response.doc = "response at the final time, one value per sample";
    for (std::uint64_t s = 0; s < samples; ++s)
      final_response.values.push_back(results[s * values + output_points_ - 1]);
    sink.samples(std::move(final_response));

    drillsim::Plot plot;
    plot.name = "response_variance";
    plot.title = "Variance of the response: Monte Carlo (+-2 SE band) vs exact";
    plot.x_label = "time (s)";
    plot.y_label = "variance (" + u2 + ")";
    plot.series.push_back({table.name, "time", "variance_mc_minus_2se", "variance_mc_plus_2se", "Monte Carlo +-2 SE",
                           drillsim::SeriesStyle::band});
    plot.series.push_back({table.name, "time", "variance_mc", "", "Monte Carlo", drillsim::SeriesStyle::line});
    if (exact)
      plot.series.push_back({table.name, "time", "variance_exact", "",
                             white ? "exact (Van Loan)" : "exact (random constant force)",
                             drillsim::SeriesStyle::line});
    sink.plot(std::move(plot));
    return Status::ok();
  }

  /// Names of the per-sample quantities, in the order of `quantities` in run_checked().
  [[nodiscard]] std::vector<std::string> quantity_names() const {
    return {"response_final_" + unit_, "response_squared_final_" + unit_ + "2", "velocity_final_" + unit_ + "_per_s",
            "velocity_squared_final_" + unit_ + "2_per_s2"};
  }

  std::uint64_t samples_;
  double dt_, duration_;
  std::size_t output_points_, steps_ = 0;
  std::string response_dof_, unit_;
  bool start_stationary_;
  drillsim::adaptive::Settings adaptive_;
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(LinearMonteCarlo, "linear_monte_carlo", "1.0.0",
                       "Monte Carlo of a linear model under a random force, checked against the exact covariance")
